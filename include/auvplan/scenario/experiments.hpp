#pragma once
// The paper's experiments (section VI): Table II (G1 and G2, PSO and GA, several seeds)
// and the Monte Carlo study of Fig. 8 (100 random 20-waypoint topologies). Runs are
// independent jobs; with several threads they run in parallel, and since every run's seed
// is derived from the base seed and the run's index, and results are gathered in job
// order, the numbers (apart from CPU times) do not depend on the thread count.
// The CLI (`auvplan experiment`) only parses flags and prints; see docs/paper-reproduction.md.

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "auvplan/eval/cost.hpp"
#include "auvplan/eval/metrics.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"
#include "auvplan/planners/planner.hpp"
#include "auvplan/scenario/generator.hpp"

namespace auvplan {

/// Descriptive statistics of a sample; all NaN when it is empty.
struct Summary {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();  ///< sample (n-1); 0 for one value
  double min = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();  ///< mean of the middle two if even
  double max = std::numeric_limits<double>::quiet_NaN();
};
Summary summarise(std::span<const double> values);

/// How one planner is run in an experiment.
struct PlannerSetup {
  std::string name{};
  PlannerParams params{};
  double time_limit = -1.0;      ///< seconds per run, < 0: none
  std::int64_t iterations = -1;  ///< < 0: the planner's default
  bool cpu_time = false;         ///< the limit counts CPU seconds (StopCondition::with_cpu_clock)
  int threads = 1;               ///< the planner's own threads (SolveOptions::threads)
  /// One run per scenario instead of one per seed (a deterministic planner: exact).
  bool once_per_scenario = false;
};

struct PlannerAvailability {
  std::string name;
  bool available = true;
  std::string reason;  ///< why not, when unavailable
};

/// Creates each planner once: a factory throwing an InputError that says "not available"
/// marks the planner unavailable (a build without it); any other error propagates.
std::vector<PlannerAvailability> check_planners(const std::vector<PlannerSetup>& planners);

/// One planner run on one mission, evaluated and independently validated.
struct RunRecord {
  std::string scenario;
  std::uint64_t scenario_seed = 0;
  std::string planner;
  std::size_t run = 0;     ///< seed index (Table II) or Monte Carlo run
  std::uint64_t seed = 0;  ///< the planner's seed
  SolveStatus status = SolveStatus::NoFeasible;
  bool found_feasible = false;
  double seconds = 0.0;
  std::int64_t iterations = 0;
  std::string route;  ///< waypoint ids separated by spaces
  RouteMetrics metrics;
  bool valid = false;      ///< the validator accepts the returned route
  std::string validation;  ///< the validator's summary
  /// What the paper's rule (lowest cost seen, feasible or not) would have returned.
  std::string best_cost_route;
  RouteMetrics best_cost;
  std::vector<double> convergence;  ///< the planner's best cost per iteration
};

/// Runs `setup` once on `mission` with `seed` (one planner thread).
RunRecord run_planner_once(const Mission& mission, const PlannerSetup& setup, std::uint64_t seed,
                           const CostParams& cost);

/// Called after each finished run (from worker threads, one call at a time).
using ProgressFn = std::function<void(std::size_t done, std::size_t total, const RunRecord& last)>;

/// Per scenario and planner, over its runs.
struct Aggregate {
  std::string scenario;
  std::string planner;
  std::size_t runs = 0;
  Summary seconds, cost, travel_time, distance, weight, tasks, violation;
  double feasible_rate = 0.0;  ///< returned route feasible
  double valid_rate = 0.0;     ///< returned route passes the validator
  /// The paper's rule: the best-cost route's metrics.
  double best_cost_feasible_rate = 0.0;
  Summary best_cost_cost, best_cost_violation, best_cost_travel_time, best_cost_weight;
  /// Percent below the best feasible weight any planner found on the same mission (the
  /// optimum when `reference_optimal`); over runs with a feasible route.
  Summary gap;
  bool reference_optimal = false;
  /// Runs whose feasible weight reaches the reference (within a relative 1e-9).
  std::size_t reached_reference = 0;
};

/// Groups runs by (scenario, planner) in order of first appearance. The gap reference is
/// per mission, i.e. per (scenario, scenario_seed).
std::vector<Aggregate> aggregate_runs(const std::vector<RunRecord>& runs);

struct ScenarioInfo {
  std::string name;
  std::uint64_t seed = 0;
  std::int64_t waypoints = 0;
  std::int64_t edges = 0;
  double time_available = 0.0;
};

struct ExperimentResult {
  std::vector<ScenarioInfo> scenarios;  ///< Monte Carlo: the first run's, as an example
  std::vector<PlannerAvailability> planners;
  std::vector<RunRecord> runs;  ///< in job order, whatever the thread count
  std::vector<Aggregate> aggregates;
};

/// PSO and GA (the paper's columns, in its order), then auto (1 s) and exact (60 s, once
/// per scenario) for reference. GA and PSO run to their own termination rule, capped at
/// 120 s.
std::vector<PlannerSetup> default_table2_planners();

struct Table2Config {
  std::vector<std::string> scenarios = {"G1", "G2"};  ///< preset names
  std::uint64_t scenario_seed = 1;  ///< one fixed graph per scenario, like the paper's
  /// Instead: a new graph per seed index k (generator seed scenario_seed + k), on which
  /// every planner runs with seed base_seed + k (exact: once per graph).
  bool vary_graph = false;
  std::vector<PlannerSetup> planners = default_table2_planners();
  int seeds = 10;
  std::uint64_t base_seed = 1;  ///< seed index k runs with planner seed base_seed + k
  int threads = 1;
  CostParams cost;
};

/// Table II: every scenario x planner x seed. Unavailable planners are skipped (and listed).
ExperimentResult run_table2(const Table2Config& config, const ProgressFn& progress = {});

struct MonteCarloConfig {
  int runs = 100;
  std::uint64_t base_seed =
      1;  ///< run k: topology seed Rng::stream(base, k)(), planner seed base + k
  std::vector<PlannerSetup> planners = {{"pso", {}, 120.0}, {"ga", {}, 120.0}};
  int threads = 1;
  CostParams cost;
  ScenarioSpec scenario = scenario_preset("montecarlo");  ///< its seed is replaced per run
};

/// Fig. 8: a new random topology per run, every planner on it.
ExperimentResult run_montecarlo(const MonteCarloConfig& config, const ProgressFn& progress = {});

/// The topology seed of Monte Carlo run k (so `auvplan generate --seed` can recreate it).
std::uint64_t montecarlo_topology_seed(std::uint64_t base_seed, std::size_t run);

/// Fig. 7: the best cost per iteration of each planner on one graph, same seed.
struct ConvergenceConfig {
  std::string scenario = "G2";  ///< the paper's Fig. 7 graph has 100 nodes
  std::uint64_t scenario_seed = 1;
  /// 250 iterations each, as the paper's text says for the figure.
  std::vector<PlannerSetup> planners = {
      PlannerSetup{.name = "pso", .params = {}, .iterations = 250},
      PlannerSetup{.name = "ga", .params = {}, .iterations = 250}};
  std::uint64_t seed = 1;
  CostParams cost;
};

struct ConvergenceResult {
  ScenarioInfo scenario;
  std::vector<PlannerAvailability> planners;
  std::vector<RunRecord> runs;  ///< one per available planner, with its convergence curve
};

ConvergenceResult run_convergence(const ConvergenceConfig& config);

/// "iteration,<planner>,<planner>..." with one line per iteration; a curve that ended
/// early (a stall rule) leaves its later cells empty.
std::string convergence_csv(const ConvergenceResult& result);

/// One CSV line per run (header first).
std::string runs_csv(const std::vector<RunRecord>& runs);
/// One CSV line per aggregate: median / mean / sd of each metric, rates.
std::string aggregates_csv(const std::vector<Aggregate>& aggregates);

/// A column of the paper's Table II, as printed.
struct PaperTable2Column {
  const char* scenario;
  const char* planner;
  double cpu_seconds;
  double best_cost;
  double time_available;
  double travel_time;
  double distance;  ///< PSO on G2 is printed as 678532, evidently a typo for ~67853
  double weight;
  int tasks;
  double violation;
  const char* feasibility;
};
std::span<const PaperTable2Column> paper_table2();
/// The paper's column for (scenario, planner), or nullptr.
const PaperTable2Column* paper_table2_column(std::string_view scenario, std::string_view planner);

}  // namespace auvplan
