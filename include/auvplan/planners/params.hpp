#pragma once
// Planner parameters declared once: name, type, default, bounds, one-line description and
// level. The same declaration parses `--param key=value`, lists the parameters
// (`auvplan params P`, `--param help`) and is checked against docs/parameters.md by a test.

#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

enum class ParamType { Boolean, Integer, Real };
const char* to_string(ParamType t) noexcept;

/// Tuning knobs most users never touch are Advanced; `auvplan params` lists both levels.
enum class ParamLevel { Basic, Advanced };

/// What a declaration says of one parameter (for listings and docs; no field access).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Real;
  std::string default_value;  ///< as the user would type it
  double lo = 0.0;            ///< bounds, inclusive (Boolean: 0 and 1)
  double hi = 0.0;
  std::string description;  ///< one line
  ParamLevel level = ParamLevel::Basic;
};

/// "[lo, hi]" (Boolean: "true / false"), with integers printed as integers.
std::string format_range(const ParamSpec& spec);

/// The parameters as aligned text lines for a terminal (`--param help`).
std::string param_listing(const std::vector<ParamSpec>& specs);
/// The parameters as a Markdown table (docs/parameters.md holds one per planner, and a test
/// checks that each equals this).
std::string param_markdown_table(const std::vector<ParamSpec>& specs);

namespace detail {
// Parse one value of the given type; throw PlannerOptionError naming planner and key.
std::int64_t parse_integer(const std::string& planner, const std::string& key,
                           const std::string& text, double lo, double hi);
double parse_real(const std::string& planner, const std::string& key, const std::string& text,
                  double lo, double hi);
bool parse_boolean(const std::string& planner, const std::string& key, const std::string& text);
std::string format_number(double v, ParamType t);
[[noreturn]] void throw_unknown(const std::string& planner, const std::string& key,
                                const std::vector<std::string>& known);
}  // namespace detail

/// The declared parameters of one planner, bound to the fields of its typed struct `P`.
/// Defaults are the struct's own member initialisers, so they are written once. A field
/// deeper in `P` is reached by an accessor usable on `P&` and `const P&`:
/// `[](auto& p) -> auto& { return p.search.perturb_fraction; }`.
///
///   static const ParamTable<GaParams> table = ParamTable<GaParams>("ga")
///       .integer("population", &GaParams::population, 2, 100000, "chromosomes a generation");
template <class P>
class ParamTable {
 public:
  explicit ParamTable(std::string planner) : planner_(std::move(planner)) {}

  /// An integer field (any integral type), bounds inclusive.
  template <class Int>
  ParamTable&& integer(std::string name, Int P::*field, std::int64_t lo, std::int64_t hi,
                       std::string description, ParamLevel level = ParamLevel::Basic) && {
    return std::move(*this).integer(std::move(name), access(field), lo, hi, std::move(description),
                                    level);
  }
  template <class Access>
  ParamTable&& integer(std::string name, Access field, std::int64_t lo, std::int64_t hi,
                       std::string description, ParamLevel level = ParamLevel::Basic) && {
    add(
        ParamType::Integer, std::move(name), static_cast<double>(lo), static_cast<double>(hi),
        std::move(description), level,
        [field](const P& p) { return static_cast<double>(field(p)); },
        [field, lo, hi](P& p, const std::string& planner, const std::string& key,
                        const std::string& text) {
          using Int = std::remove_reference_t<decltype(field(p))>;
          field(p) = static_cast<Int>(detail::parse_integer(
              planner, key, text, static_cast<double>(lo), static_cast<double>(hi)));
        });
    return std::move(*this);
  }

  /// A real-valued field, bounds inclusive.
  ParamTable&& real(std::string name, double P::*field, double lo, double hi,
                    std::string description, ParamLevel level = ParamLevel::Basic) && {
    return std::move(*this).real(std::move(name), access(field), lo, hi, std::move(description),
                                 level);
  }
  template <class Access>
  ParamTable&& real(std::string name, Access field, double lo, double hi, std::string description,
                    ParamLevel level = ParamLevel::Basic) && {
    add(
        ParamType::Real, std::move(name), lo, hi, std::move(description), level,
        [field](const P& p) { return static_cast<double>(field(p)); },
        [field, lo, hi](P& p, const std::string& planner, const std::string& key,
                        const std::string& text) {
          field(p) = detail::parse_real(planner, key, text, lo, hi);
        });
    return std::move(*this);
  }

  /// A true/false field (also accepts 1 / 0).
  ParamTable&& boolean(std::string name, bool P::*field, std::string description,
                       ParamLevel level = ParamLevel::Basic) && {
    return std::move(*this).boolean(std::move(name), access(field), std::move(description), level);
  }
  template <class Access>
  ParamTable&& boolean(std::string name, Access field, std::string description,
                       ParamLevel level = ParamLevel::Basic) && {
    add(
        ParamType::Boolean, std::move(name), 0.0, 1.0, std::move(description), level,
        [field](const P& p) { return field(p) ? 1.0 : 0.0; },
        [field](P& p, const std::string& planner, const std::string& key, const std::string& text) {
          field(p) = detail::parse_boolean(planner, key, text);
        });
    return std::move(*this);
  }

  /// Every parameter of `inner` (another planner's table), reached through `part`, an
  /// accessor of the `Q` inside `P`: a planner that runs another one takes its parameters.
  template <class Q, class Access>
  ParamTable&& include(const ParamTable<Q>& inner, Access part) && {
    for (const auto& e : inner.entries_) {
      entries_.push_back(Entry{
          e.spec, [part, get = e.get](const P& p) { return get(part(p)); },
          [part, set = e.set](P& p, const std::string& planner, const std::string& key,
                              const std::string& text) { set(part(p), planner, key, text); }});
    }
    for (const auto& rule : inner.checks_) {
      checks_.push_back([part, rule](const P& p) { rule(part(p)); });
    }
    return std::move(*this);
  }

  /// A rule across parameters, run after parsing (throw PlannerOptionError on failure).
  ParamTable&& check(std::function<void(const P&)> rule) && {
    checks_.push_back(std::move(rule));
    return std::move(*this);
  }

  /// `P{}` with the given values; unknown keys and out-of-range values are
  /// PlannerOptionErrors (an InputError: CLI exit 2, HTTP 400).
  P parse(const PlannerParams& params) const {
    P p{};
    for (const auto& [key, text] : params) {
      const Entry* e = find(key);
      if (e == nullptr) detail::throw_unknown(planner_, key, names());
      e->set(p, planner_, key, text);
    }
    for (const auto& rule : checks_) rule(p);
    return p;
  }

  /// Every parameter in declaration order, with the defaults of `P{}`.
  std::vector<ParamSpec> specs() const {
    const P defaults{};
    std::vector<ParamSpec> out;
    out.reserve(entries_.size());
    for (const auto& e : entries_) {
      ParamSpec s = e.spec;
      s.default_value = detail::format_number(e.get(defaults), s.type);
      out.push_back(std::move(s));
    }
    return out;
  }

  const std::string& planner() const noexcept { return planner_; }

 private:
  template <class>
  friend class ParamTable;

  struct Entry {
    ParamSpec spec;
    std::function<double(const P&)> get;
    std::function<void(P&, const std::string&, const std::string&, const std::string&)> set;
  };

  template <class T>
  static auto access(T P::*field) {
    return [field](auto& p) -> auto& { return p.*field; };
  }

  void add(
      ParamType type, std::string name, double lo, double hi, std::string description,
      ParamLevel level, std::function<double(const P&)> get,
      std::function<void(P&, const std::string&, const std::string&, const std::string&)> set) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.lo = lo;
    s.hi = hi;
    s.description = std::move(description);
    s.level = level;
    entries_.push_back(Entry{std::move(s), std::move(get), std::move(set)});
  }

  const Entry* find(const std::string& key) const {
    for (const auto& e : entries_) {
      if (e.spec.name == key) return &e;
    }
    return nullptr;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.spec.name);
    return out;
  }

  std::string planner_;
  std::vector<Entry> entries_;
  std::vector<std::function<void(const P&)>> checks_;
};

}  // namespace auvplan
