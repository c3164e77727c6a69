#pragma once
// Pieces several subcommands share: planner flags, output of a route, the terminal table.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/eval/cost.hpp"
#include "auvplan/eval/metrics.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan::cli {

/// Flags every planning subcommand takes (solve, replan, simulate, bench...).
struct PlannerFlags {
  std::string planner = "auto";
  std::uint64_t seed = 1;
  std::int64_t iterations = -1;
  double time_limit = -1.0;
  bool cpu_time = false;  ///< --cpu-time: limits count CPU seconds, not wall-clock ones
  int threads = 1;
  std::vector<std::string> params;  ///< "key=value"
  CostParams cost;
  bool verbose = false;

  void add_to(CLI::App& app, const std::string& default_planner = "auto");
  StopCondition stop() const;
  SolveOptions options() const;
  PlannerParams planner_params() const;
};

/// A CLI11 check for a number in [lo, hi] that also refuses NaN (CLI::Range lets it through).
CLI::Validator finite_in(double lo, double hi);
/// A time limit in seconds: -1 (none) or 0 to 1e7 (not infinity: a run would never end).
CLI::Validator seconds_or_none();
/// A seed: decimal digits that fit in 64 bits (CLI11 turned "-1" and 2^64 into 2^64 - 1).
CLI::Validator seed_value();
/// --phi1, --phi2, --eta, --beta, --gamma (eq. 10-14), each finite and >= 0.
void add_cost_flags(CLI::App& app, CostParams& cost);
/// --cpu-time: the time limits of the command count CPU seconds (StopCondition::with_cpu_clock).
void add_cpu_time_flag(CLI::App& app, bool& cpu_time);

/// Runs `flags.planner` on `mission`; the result's route is what the user gets.
SolveResult run_planner(const Mission& mission, const PlannerFlags& flags,
                        std::optional<Route> warm_start = std::nullopt);

/// One line per metric, aligned, for the terminal.
std::string metrics_table(const Mission& mission, const SolveResult* result, const RouteMetrics& m);

/// The route as its waypoint ids, "[1, 17, 36, 50]".
std::string route_ids(const Mission& mission, const Route& route);

}  // namespace auvplan::cli
