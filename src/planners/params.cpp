#include "auvplan/planners/params.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "auvplan/model/errors.hpp"

namespace auvplan {

double ParamReader::get_double(const std::string& key, double fallback, double lo, double hi) {
  used_.insert(key);
  const auto it = params_.find(key);
  if (it == params_.end()) return fallback;
  const std::string& text = it->second;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v)) {
    throw PlannerOptionError(planner_, key, "expected a number, got \"" + text + "\"");
  }
  if (v < lo || v > hi) {
    throw PlannerOptionError(planner_, key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  }
  return v;
}

std::int64_t ParamReader::get_int(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                  std::int64_t hi) {
  used_.insert(key);
  const auto it = params_.find(key);
  if (it == params_.end()) return fallback;
  const std::string& text = it->second;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    throw PlannerOptionError(planner_, key, "expected an integer, got \"" + text + "\"");
  }
  if (v < lo || v > hi) {
    throw PlannerOptionError(planner_, key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  }
  return v;
}

bool ParamReader::get_bool(const std::string& key, bool fallback) {
  used_.insert(key);
  const auto it = params_.find(key);
  if (it == params_.end()) return fallback;
  if (it->second == "true" || it->second == "1") return true;
  if (it->second == "false" || it->second == "0") return false;
  throw PlannerOptionError(planner_, key, "expected true or false, got \"" + it->second + "\"");
}

void ParamReader::finish() const {
  for (const auto& [key, value] : params_) {
    if (used_.count(key) == 0) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw PlannerOptionError(planner_, key,
                               "unknown parameter; known: " + (known.empty() ? "none" : known));
    }
  }
}

}  // namespace auvplan
