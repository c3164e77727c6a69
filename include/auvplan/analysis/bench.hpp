#pragma once
// The benchmark runner behind `auvplan bench`: a planner over a folder of missions and
// instances, several seeds each, every route checked by the independent validator, gaps
// to reference values (docs/benchmarks.md).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/planners/planner.hpp"

namespace auvplan {

struct BenchOptions {
  std::string folder;                       ///< searched recursively; or one instance file
  std::vector<std::string> reference_csvs;  ///< ReferenceTable files (optional)
  std::string planner = "auto";
  PlannerParams params;
  double time_limit = 0.1;       ///< seconds per run; < 0: none
  bool cpu_time = false;         ///< the limit counts CPU seconds (StopCondition::with_cpu_clock)
  std::int64_t iterations = -1;  ///< per run; < 0: the planner's default
  int seeds = 3;                 ///< runs per instance, seeds first_seed, first_seed + 1, ...
  std::uint64_t first_seed = 1;
  int threads = 1;                 ///< SolveOptions::threads of each run
  std::int64_t max_n = -1;         ///< skip instances with more waypoints; < 0: no limit
  std::string filter;              ///< keep instances whose relative path contains this
  bool stop_at_reference = false;  ///< a run may stop once it reaches the reference value
  CostParams cost;
  /// Makes the planner of each run (a fresh one per run); when empty,
  /// make_planner(planner, params). Tests inject fakes here.
  std::function<std::unique_ptr<Planner>()> planner_factory;
};

struct RunRecord {
  std::string instance;  ///< path relative to the folder, '/' separators
  std::size_t n = 0;     ///< waypoints
  std::uint64_t seed = 0;
  double value = 0.0;  ///< validated weight of the route; 0 when it is not feasible
  double reference = std::numeric_limits<double>::quiet_NaN();
  std::string reference_status;  ///< "optimal", "best-known", "proven" (by a run), ""
  double gap = std::numeric_limits<double>::quiet_NaN();  ///< relative_gap(reference, value)
  double seconds = 0.0;                                   ///< wall time of solve()
  SolveStatus status = SolveStatus::NoFeasible;
  bool feasible = false;  ///< auvplan::validate accepted the route
  double bound = std::numeric_limits<double>::infinity();
  std::int64_t iterations = 0;
};

struct InstanceSummary {
  std::string instance;
  std::size_t n = 0;
  double reference = std::numeric_limits<double>::quiet_NaN();
  std::string reference_status;
  int runs = 0;
  int feasible_runs = 0;
  int hits = 0;  ///< runs with gap <= kHitTolerance
  double best_value = 0.0;
  double mean_value = 0.0;
  double best_gap = std::numeric_limits<double>::quiet_NaN();
  double mean_gap = std::numeric_limits<double>::quiet_NaN();
  double max_gap = std::numeric_limits<double>::quiet_NaN();
  double median_seconds = 0.0;
  std::string statuses;  ///< the distinct run statuses, "feasible" or "optimal/feasible"
  /// Non-empty when the runs contradict the reference: a feasible route above an "optimal"
  /// reference, a proof of optimality or an upper bound below any reference. Then the
  /// reference, a reader or a planner is wrong, and the report says which instance.
  std::string conflict;
};

struct OverallSummary {
  int instances = 0;
  int runs = 0;
  int runs_with_reference = 0;
  int feasible_runs = 0;
  double mean_gap = std::numeric_limits<double>::quiet_NaN();  ///< over runs
  double max_gap = std::numeric_limits<double>::quiet_NaN();   ///< over runs
  int hits = 0;                                                ///< runs
  int instances_hit = 0;  ///< instances whose best run hits (best of the seeds)
  double mean_best_gap = std::numeric_limits<double>::quiet_NaN();  ///< over instances
  double median_seconds = std::numeric_limits<double>::quiet_NaN();
  double max_seconds = std::numeric_limits<double>::quiet_NaN();
  int conflicts = 0;  ///< instances with an InstanceSummary::conflict
};

struct BenchReport {
  std::string planner;
  double time_limit = -1.0;
  int seeds = 0;
  int threads = 1;
  std::vector<RunRecord> runs;  ///< instance order, then seed order
  std::vector<InstanceSummary> instances;
  OverallSummary overall;
};

/// Called after each run: the record, runs done so far, total runs planned.
using BenchProgress = std::function<void(const RunRecord&, std::size_t, std::size_t)>;

/// Instance files under `folder` (recursive: .json, .oplib, .txt; README*, *.route.json and
/// hidden files skipped), as sorted relative paths; `folder` may also be one file. IoError when the
/// folder does not exist.
std::vector<std::string> discover_instances(const std::string& folder);

/// Runs the benchmark. InputError for an unknown planner or a malformed instance / CSV;
/// InternalError when a planner reports a feasible route that the validator rejects.
BenchReport run_benchmark(const BenchOptions& options, const BenchProgress& progress = {});

/// Aggregates the runs of one instance (all with the same instance) / of a whole report.
InstanceSummary summarise_instance(const std::vector<RunRecord>& runs);
OverallSummary summarise(const std::vector<RunRecord>& runs,
                         const std::vector<InstanceSummary>& instances);

/// The readable table: one line per instance, then the overall lines.
std::string format_table(const BenchReport& report);
/// One CSV row per run (header first).
std::string runs_csv(const BenchReport& report);

}  // namespace auvplan
