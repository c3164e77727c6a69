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

std::string param_listing(const std::vector<ParamSpec>& specs) {
  std::size_t name_width = 4;
  std::size_t default_width = 7;
  std::size_t range_width = 5;
  for (const auto& s : specs) {
    name_width = std::max(name_width, s.name.size());
    default_width = std::max(default_width, s.default_value.size());
    range_width = std::max(range_width, format_range(s).size());
  }
  std::string out = fmt::format("{:<{}}  {:<4}  {:<{}}  {:<{}}  {}\n", "name", name_width, "type",
                                "default", default_width, "range", range_width, "description");
  for (const auto& s : specs) {
    out +=
        fmt::format("{:<{}}  {:<4}  {:<{}}  {:<{}}  {}{}\n", s.name, name_width, to_string(s.type),
                    s.default_value, default_width, format_range(s), range_width, s.description,
                    s.level == ParamLevel::Advanced ? " (advanced)" : "");
  }
  return out;
}

std::string param_markdown_table(const std::vector<ParamSpec>& specs) {
  std::string out = "| name | type | default | range | level | description |\n";
  out += "|---|---|---|---|---|---|\n";
  for (const auto& s : specs) {
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", s.name, to_string(s.type),
                       s.default_value, format_range(s),
                       s.level == ParamLevel::Advanced ? "advanced" : "basic", s.description);
  }
  return out;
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

}  // namespace auvplan
