#include "auvplan/planners/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace auvplan {

const char* to_string(ParamType t) noexcept {
  switch (t) {
    case ParamType::Boolean:
      return "bool";
    case ParamType::Integer:
      return "int";
    case ParamType::Real:
      return "real";
  }
  return "?";
}

std::string format_range(const ParamSpec& spec) {
  if (spec.type == ParamType::Boolean) return "true / false";
  return fmt::format("[{}, {}]", detail::format_number(spec.lo, spec.type),
                     detail::format_number(spec.hi, spec.type));
}

namespace detail {

std::string format_number(double v, ParamType t) {
  if (t == ParamType::Boolean) return v != 0.0 ? "true" : "false";
  if (t == ParamType::Integer) {
    const auto i = static_cast<std::int64_t>(v);
    // Powers of two beyond a million read better as such ("2^40").
    if (i > (1 << 20) && (i & (i - 1)) == 0) {
      int k = 0;
      while ((std::int64_t{1} << k) < i) ++k;
      return fmt::format("2^{}", k);
    }
    return fmt::format("{}", i);
  }
  return fmt::format("{}", v);
}

std::int64_t parse_integer(const std::string& planner, const std::string& key,
                           const std::string& text, double lo, double hi) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    throw PlannerOptionError(planner, key, "expected an integer, got \"" + text + "\"");
  }
  if (static_cast<double>(v) < lo || static_cast<double>(v) > hi) {
    throw PlannerOptionError(
        planner, key,
        fmt::format("must be in [{}, {}], got {}", format_number(lo, ParamType::Integer),
                    format_number(hi, ParamType::Integer), v));
  }
  return v;
}

double parse_real(const std::string& planner, const std::string& key, const std::string& text,
                  double lo, double hi) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v)) {
    throw PlannerOptionError(planner, key, "expected a number, got \"" + text + "\"");
  }
  if (v < lo || v > hi) {
    throw PlannerOptionError(planner, key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  }
  return v;
}

bool parse_boolean(const std::string& planner, const std::string& key, const std::string& text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw PlannerOptionError(planner, key, "expected true or false, got \"" + text + "\"");
}

void throw_unknown(const std::string& planner, const std::string& key,
                   const std::vector<std::string>& known) {
  std::vector<std::string> sorted = known;
  std::sort(sorted.begin(), sorted.end());
  std::string list;
  for (const auto& k : sorted) list += (list.empty() ? "" : ", ") + k;
  throw PlannerOptionError(planner, key,
                           "unknown parameter; known: " + (list.empty() ? "none" : list) +
                               " (auvplan params " + planner + ")");
}

}  // namespace detail

// --- transitional ---

double ParamReader::get_double(const std::string& key, double fallback, double lo, double hi) {
  used_.push_back(key);
  const auto it = params_.find(key);
  return it == params_.end() ? fallback : detail::parse_real(planner_, key, it->second, lo, hi);
}

std::int64_t ParamReader::get_int(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                  std::int64_t hi) {
  used_.push_back(key);
  const auto it = params_.find(key);
  return it == params_.end()
             ? fallback
             : detail::parse_integer(planner_, key, it->second, static_cast<double>(lo),
                                     static_cast<double>(hi));
}

bool ParamReader::get_bool(const std::string& key, bool fallback) {
  used_.push_back(key);
  const auto it = params_.find(key);
  return it == params_.end() ? fallback : detail::parse_boolean(planner_, key, it->second);
}

void ParamReader::finish() const {
  for (const auto& [key, value] : params_) {
    if (std::find(used_.begin(), used_.end(), key) == used_.end()) {
      detail::throw_unknown(planner_, key, used_);
    }
  }
}

}  // namespace auvplan
