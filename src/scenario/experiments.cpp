// Table II and Fig. 8 runners: independent (mission, planner, seed) jobs over a small pool
// of threads, gathered in job order.

#include "auvplan/scenario/experiments.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/planners/registry.hpp"

namespace auvplan {
namespace {

struct Job {
  const Mission* mission = nullptr;
  std::string scenario;
  std::uint64_t scenario_seed = 0;
  const PlannerSetup* setup = nullptr;
  std::size_t run = 0;
  std::uint64_t seed = 0;
};

std::string ids_of(const Mission& mission, const Route& route) {
  std::string out;
  for (NodeIndex i : route.nodes) {
    if (!out.empty()) out += ' ';
    out += mission.waypoint(i).id;
  }
  return out;
}

// Runs every job; results in job order. The first exception (in job order) is rethrown
// after all workers have stopped.
std::vector<RunRecord> run_jobs(const std::vector<Job>& jobs, int threads, const CostParams& cost,
                                const ProgressFn& progress) {
  std::vector<RunRecord> results(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  std::size_t done = 0;

  auto worker = [&] {
    for (;;) {
      if (failed.load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= jobs.size()) return;
      const Job& job = jobs[k];
      try {
        RunRecord r = run_planner_once(*job.mission, *job.setup, job.seed, cost);
        r.scenario = job.scenario;
        r.scenario_seed = job.scenario_seed;
        r.run = job.run;
        results[k] = std::move(r);
        if (progress) {
          const std::lock_guard lock(progress_mutex);
          progress(++done, jobs.size(), results[k]);
        }
      } catch (...) {
        errors[k] = std::current_exception();
        failed.store(true);
      }
    }
  };

  const auto pool = static_cast<std::size_t>(std::max(1, threads));
  if (pool == 1 || jobs.size() <= 1) {
    worker();
  } else {
    std::vector<std::jthread> workers;
    for (std::size_t t = 0; t < std::min(pool, jobs.size()); ++t) workers.emplace_back(worker);
  }  // jthreads join here
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return results;
}

std::vector<PlannerSetup> available_setups(const std::vector<PlannerSetup>& planners,
                                           const std::vector<PlannerAvailability>& availability) {
  std::vector<PlannerSetup> out;
  for (std::size_t i = 0; i < planners.size(); ++i) {
    if (availability[i].available) out.push_back(planners[i]);
  }
  return out;
}

void check_counts(int count, const char* option, int threads) {
  if (count < 1 || count > 100000) {
    throw InputError("experiment", option, fmt::format("must be in [1, 100000], got {}", count));
  }
  if (threads < 1 || threads > 256) {
    throw InputError("experiment", "--threads",
                     fmt::format("must be in [1, 256], got {}", threads));
  }
}

ScenarioInfo info_of(const ScenarioSpec& s, const MissionSpec& m) {
  return {s.name, s.seed, static_cast<std::int64_t>(m.waypoints.size()),
          static_cast<std::int64_t>(m.edges.size()), m.time_available};
}

}  // namespace

std::vector<PlannerAvailability> check_planners(const std::vector<PlannerSetup>& planners) {
  std::vector<PlannerAvailability> out;
  for (const auto& p : planners) {
    PlannerAvailability a;
    a.name = p.name;
    try {
      (void)make_planner(p.name, p.params);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find("not available") == std::string::npos) throw;
      a.available = false;
      a.reason = what;
    }
    out.push_back(std::move(a));
  }
  return out;
}

RunRecord run_planner_once(const Mission& mission, const PlannerSetup& setup, std::uint64_t seed,
                           const CostParams& cost) {
  auto planner = make_planner(setup.name, setup.params);
  SolveOptions options;
  options.seed = seed;
  options.threads = setup.threads;
  options.cost = cost;
  StopCondition stop;
  if (setup.time_limit >= 0.0) stop.with_time_limit(setup.time_limit);
  if (setup.cpu_time) stop.with_cpu_clock();
  if (setup.iterations >= 0) stop.with_max_iterations(setup.iterations);

  const auto t0 = std::chrono::steady_clock::now();
  const SolveResult result = planner->solve(mission, stop, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  RunRecord r;
  r.planner = setup.name;
  r.seed = seed;
  r.status = result.status;
  r.found_feasible = result.found_feasible;
  r.seconds = result.seconds > 0.0 ? result.seconds : wall;
  r.iterations = result.iterations;
  r.route = ids_of(mission, result.route);
  r.metrics = evaluate(mission, result.route, cost);
  const ValidationReport report = validate(mission, result.route);
  r.valid = report.ok();
  r.validation = report.summary();
  const Route& best_cost = result.best_cost_route ? *result.best_cost_route : result.route;
  r.best_cost_route = ids_of(mission, best_cost);
  r.best_cost = evaluate(mission, best_cost, cost);
  r.convergence = result.convergence;
  return r;
}

std::vector<PlannerSetup> default_table2_planners() {
  PlannerSetup exact{"exact", {}, 60.0};
  exact.once_per_scenario = true;
  return {{"pso", {}, 120.0}, {"ga", {}, 120.0}, {"auto", {}, 1.0}, exact};
}

ExperimentResult run_table2(const Table2Config& config, const ProgressFn& progress) {
  check_counts(config.seeds, "--seeds", config.threads);
  ExperimentResult out;
  out.planners = check_planners(config.planners);
  const std::vector<PlannerSetup> planners = available_setups(config.planners, out.planners);

  // missions[m][g]: scenario m, graph g (one graph, or one per seed index with vary_graph).
  const int graphs = config.vary_graph ? config.seeds : 1;
  std::vector<std::vector<std::unique_ptr<Mission>>> missions(config.scenarios.size());
  std::vector<std::vector<std::uint64_t>> graph_seeds(config.scenarios.size());
  for (std::size_t m = 0; m < config.scenarios.size(); ++m) {
    for (int g = 0; g < graphs; ++g) {
      ScenarioSpec s = scenario_preset(config.scenarios[m]);
      s.seed = config.scenario_seed + static_cast<std::uint64_t>(g);
      MissionSpec spec = generate_scenario(s);
      if (g == 0) out.scenarios.push_back(info_of(s, spec));
      graph_seeds[m].push_back(s.seed);
      missions[m].push_back(std::make_unique<Mission>(std::move(spec)));
    }
  }

  std::vector<Job> jobs;
  for (std::size_t m = 0; m < missions.size(); ++m) {
    for (const auto& p : planners) {
      // A deterministic planner runs once per graph; the others once per seed index.
      const int runs = p.once_per_scenario ? graphs : config.seeds;
      for (int k = 0; k < runs; ++k) {
        const auto g = static_cast<std::size_t>(config.vary_graph ? k : 0);
        jobs.push_back({missions[m][g].get(), out.scenarios[m].name, graph_seeds[m][g], &p,
                        static_cast<std::size_t>(k),
                        config.base_seed + static_cast<std::uint64_t>(k)});
      }
    }
  }
  out.runs = run_jobs(jobs, config.threads, config.cost, progress);
  out.aggregates = aggregate_runs(out.runs);
  return out;
}

std::uint64_t montecarlo_topology_seed(std::uint64_t base_seed, std::size_t run) {
  // Kept below 2^53 so that the seed survives a round trip through JSON tools.
  return Rng::stream(base_seed, run)() >> 11U;
}

ExperimentResult run_montecarlo(const MonteCarloConfig& config, const ProgressFn& progress) {
  check_counts(config.runs, "--runs", config.threads);
  ExperimentResult out;
  out.planners = check_planners(config.planners);
  const std::vector<PlannerSetup> planners = available_setups(config.planners, out.planners);

  std::vector<std::unique_ptr<Mission>> missions;
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < config.runs; ++k) {
    ScenarioSpec s = config.scenario;
    s.seed = montecarlo_topology_seed(config.base_seed, static_cast<std::size_t>(k));
    MissionSpec spec = generate_scenario(s);
    if (k == 0) out.scenarios.push_back(info_of(s, spec));
    seeds.push_back(s.seed);
    missions.push_back(std::make_unique<Mission>(std::move(spec)));
  }

  std::vector<Job> jobs;
  for (std::size_t k = 0; k < missions.size(); ++k) {
    for (const auto& p : planners) {
      jobs.push_back({missions[k].get(), config.scenario.name, seeds[k], &p, k,
                      config.base_seed + static_cast<std::uint64_t>(k)});
    }
  }
  out.runs = run_jobs(jobs, config.threads, config.cost, progress);
  out.aggregates = aggregate_runs(out.runs);
  return out;
}

ConvergenceResult run_convergence(const ConvergenceConfig& config) {
  ConvergenceResult out;
  out.planners = check_planners(config.planners);
  ScenarioSpec s = scenario_preset(config.scenario);
  s.seed = config.scenario_seed;
  MissionSpec spec = generate_scenario(s);
  out.scenario = info_of(s, spec);
  const Mission mission(std::move(spec));
  for (const auto& p : available_setups(config.planners, out.planners)) {
    RunRecord r = run_planner_once(mission, p, config.seed, config.cost);
    r.scenario = s.name;
    r.scenario_seed = s.seed;
    out.runs.push_back(std::move(r));
  }
  return out;
}

}  // namespace auvplan
