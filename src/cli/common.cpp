#include "cli/common.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"

namespace auvplan::cli {

void PlannerFlags::add_to(CLI::App& app, const std::string& default_planner) {
  planner = default_planner;
  std::string names;
  for (const auto& p : planner_catalogue()) names += (names.empty() ? "" : "|") + p.name;
  app.add_option("--planner", planner, "planner: " + names)->capture_default_str();
  app.add_option("--seed", seed, "random seed (same seed, same route)")
      ->check(seed_value())
      ->capture_default_str();
  app.add_option("--iterations", iterations, "iteration / generation limit (-1: planner default)");
  app.add_option("--time-limit", time_limit,
                 "wall-clock limit in seconds (-1: the planner's own end: auto and ils after "
                 "their default_time, 1 s; exact when it proves the optimum; ga and pso after "
                 "their iterations)")
      ->check(seconds_or_none());
  app.add_option("--threads", threads, "worker threads (planners that use them)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  // "--param help" lists the chosen planner's parameters and exits (--planner is parsed first:
  // CLI11 runs the callbacks in the order the options were added).
  app.add_option("--param", params,
                 "planner parameter key=value (repeatable); --param help lists them "
                 "(docs/parameters.md)")
      ->each([this](const std::string& value) {
        if (value != "help") return;
        const std::string listing = param_listing(auvplan::planner_params(planner));
        std::cout << planner << " parameters (--param key=value):\n" << listing;
        throw CLI::Success();
      });
  add_cost_flags(app, cost);
  app.add_flag("--verbose,-v", verbose, "progress on stderr");
}

namespace {

// The flag's text as CLI11 reads a double (so "1e3" and "inf" parse), else nullopt.
std::optional<double> as_number(const std::string& text) {
  double v = 0.0;
  if (!CLI::detail::lexical_cast(text, v)) return std::nullopt;
  return v;
}

}  // namespace

CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = as_number(text);
        if (!v) return fmt::format("expected a number, got {}", text);
        if (!(std::isfinite(*v) && *v >= lo && *v <= hi)) {
          return fmt::format("{} is not a finite number in [{}, {}]", text, lo, hi);
        }
        return {};
      },
      "");  // the help line says what the number is; the message says the range
}

CLI::Validator seconds_or_none() {
  static constexpr double kMaxSeconds = 1e7;
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto v = as_number(text);
        if (!v) return fmt::format("expected seconds, got {}", text);
        if (*v == -1.0 || (std::isfinite(*v) && *v >= 0.0 && *v <= kMaxSeconds)) return {};
        return fmt::format("{} is neither -1 (none) nor a number of seconds in [0, {}]", text,
                           kMaxSeconds);
      },
      "");
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end) {
          return fmt::format("expected a whole number from 0 to {}, got {}",
                             std::numeric_limits<std::uint64_t>::max(), text);
        }
        return {};
      },
      "");
}

void add_cost_flags(CLI::App& app, CostParams& cost) {
  const struct {
    const char* flag;
    double* value;
    const char* help;
  } flags[] = {{"--phi1", &cost.phi1, "eq. 10 weight of Cost_Task"},
               {"--phi2", &cost.phi2, "eq. 10 weight of Cost_Route"},
               {"--eta", &cost.eta, "eq. 14 risk coefficient"},
               {"--beta", &cost.beta, "eq. 14 priority coefficient"},
               {"--gamma", &cost.gamma, "eq. 11 violation impact"}};
  for (const auto& f : flags) {
    app.add_option(f.flag, *f.value, f.help)->check(finite_in(0.0, 1e9))->capture_default_str();
  }
}

void add_cpu_time_flag(CLI::App& app, bool& cpu_time) {
  app.add_flag("--cpu-time", cpu_time,
               "time limits count the planner thread's CPU seconds, not wall-clock ones "
               "(benchmarks on a loaded machine)");
}

StopCondition PlannerFlags::stop() const {
  StopCondition s;
  if (time_limit >= 0.0) s.with_time_limit(time_limit);
  if (cpu_time) s.with_cpu_clock();
  if (iterations >= 0) s.with_max_iterations(iterations);
  return s;
}

SolveOptions PlannerFlags::options() const {
  SolveOptions o;
  o.seed = seed;
  o.threads = threads;
  o.cost = cost;
  o.verbose = verbose;
  return o;
}

PlannerParams PlannerFlags::planner_params() const {
  PlannerParams out;
  for (const auto& p : params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("", "--param", "expected key=value, got \"" + p + "\"");
    }
    out[p.substr(0, eq)] = p.substr(eq + 1);
  }
  return out;
}

SolveResult run_planner(const Mission& mission, const PlannerFlags& flags,
                        std::optional<Route> warm_start) {
  auto planner = make_planner(flags.planner, flags.planner_params());
  SolveOptions options = flags.options();
  options.warm_start = std::move(warm_start);
  return planner->solve(mission, flags.stop(), options);
}

std::string route_ids(const Mission& mission, const Route& route) {
  std::string out = "[";
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    out += (k == 0 ? "" : ", ") + mission.waypoint(route.nodes[k]).id;
  }
  return out + "]";
}

std::string metrics_table(const Mission& mission, const SolveResult* result,
                          const RouteMetrics& m) {
  std::string out;
  auto row = [&out](const std::string& k, const std::string& v) {
    out += fmt::format("  {:<16} {}\n", k, v);
  };
  if (result != nullptr) {
    row("planner", result->planner);
    row("status", to_string(result->status));
    if (std::isfinite(result->bound)) {
      row("bound",
          fmt::format(
              "{:.4f} (gap {:.3f}%)", result->bound,
              result->bound > 0 ? 100.0 * (result->bound - m.weight) / result->bound : 0.0));
    }
    row("cpu time", fmt::format("{:.3f} s ({} iterations)", result->seconds, result->iterations));
  }
  if (result != nullptr) row("route", route_ids(mission, result->route));
  row("travel time", fmt::format("{:.1f} s of {:.1f} s", m.travel_time, mission.time_available()));
  row("distance", fmt::format("{:.1f}", m.distance));
  row("weight", fmt::format("{:.4f}", m.weight));
  row("tasks", fmt::format("{}", m.tasks));
  row("violation", fmt::format("{:.4f}", m.violation));
  row("feasible", m.feasible ? "yes" : "no");
  row("cost", fmt::format("{:.5f}", m.cost));
  return out;
}

}  // namespace auvplan::cli
