// auvplan simulate MISSION: closed-loop Monte Carlo of a plan (docs/simulation.md).

#include <fmt/format.h>

#include <iostream>
#include <mutex>

#include "auvplan/eval/validator.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"
#include "auvplan/replan/heap.hpp"
#include "auvplan/replan/replan.hpp"
#include "auvplan/sim/simulator.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct SimulateArgs {
  std::string mission;
  std::string plan;
  std::string csv;
  std::string replan = "waypoint";
  std::vector<std::string> events;
  int runs = 100;
  double cv = 0.2;
  double initial_time_limit = 1.0;
  bool no_baseline = false;
  PlannerFlags flags;
};

int run_simulate(const SimulateArgs& a) {
  const Mission mission = load_problem(a.mission);
  sim::SimOptions o;
  o.runs = a.runs;
  o.threads = a.flags.threads;
  o.seed = a.flags.seed;
  o.cv = a.cv;
  o.policy = sim::policy_from_string(a.replan);
  for (const auto& e : a.events) o.events.push_back(sim::parse_sim_event(e));
  sim::check_events(mission, o.events);  // before the plan is made: a bad event fails at once
  o.planner = a.flags.planner;
  o.params = a.flags.planner_params();
  o.plan_time_limit = a.flags.time_limit >= 0.0 ? a.flags.time_limit : 0.02;
  o.plan_iterations = a.flags.iterations;

  Route plan;
  if (!a.plan.empty()) {
    plan = read_route_json(a.plan, mission);
  } else {
    // The plan flown: one re-plan from the start, with a longer limit.
    StopCondition stop;
    stop.with_time_limit(a.initial_time_limit);
    ReplanOptions ro;
    ro.planner = o.planner;
    ro.params = o.params;
    ro.solve = a.flags.options();
    ro.solve.threads = 1;
    MissionState start;
    plan = replan(mission, start, std::nullopt, stop, ro).route;
  }
  const ValidationReport report = validate(mission, plan);
  if (!report.ok())
    throw InputError(a.plan, "", "the plan to fly is not feasible: " + report.summary());
  std::cerr << fmt::format("simulate: plan {} ({:.2f} weight, {:.0f} s of {:.0f} s)\n",
                           route_ids(mission, plan), report.weight, report.travel_time,
                           mission.time_available());

  std::vector<sim::ReplanPolicy> policies = {o.policy};
  if (o.policy != sim::ReplanPolicy::Never && !a.no_baseline)
    policies.push_back(sim::ReplanPolicy::Never);
  std::vector<sim::RunResult> all;
  std::vector<sim::Summary> summaries;
  std::mutex progress_mutex;
  for (const auto policy : policies) {
    int last_shown = -1;
    const auto progress = [&](int done, int total) {
      const std::lock_guard lock(progress_mutex);
      const int tenth = done * 10 / total;
      if (tenth != last_shown) {
        last_shown = tenth;
        std::cerr << fmt::format("\rsimulate [{}]: {}/{} runs", sim::to_string(policy), done, total)
                  << std::flush;
      }
    };
    auto runs = sim::simulate(mission, plan, o, policy, progress);
    std::cerr << "\n";
    summaries.push_back(sim::summarise(runs));
    all.insert(all.end(), runs.begin(), runs.end());
  }
  if (!a.csv.empty()) write_file_atomic(a.csv, sim::to_csv(all));
  std::cout << fmt::format("mission {}: {} runs per policy, cv {}, seed {}, planner {}\n",
                           mission.name(), o.runs, o.cv, o.seed, o.planner);
  std::cout << fmt::format("{:<9} {:>10} {:>8} {:>7} {:>9} {:>10} {:>10} {:>8} {:>10}\n", "policy",
                           "weight", "+-sd", "tasks", "on-time%", "late mean", "late max",
                           "replans", "ms/replan");
  for (const auto& s : summaries) {
    std::cout << fmt::format(
        "{:<9} {:>10.3f} {:>8.3f} {:>7.2f} {:>9.1f} {:>10.1f} {:>10.1f} {:>8.2f} {:>10.3f}\n",
        sim::to_string(s.policy), s.weight_mean, s.weight_sd, s.tasks_mean, s.on_time_percent,
        s.lateness_mean, s.lateness_max, s.replans_mean, s.planning_ms_per_replan);
  }
  return kOk;
}

const CommandRegistration registration{Command{
    "simulate", "fly a plan in a closed-loop Monte Carlo simulation, re-planning vs not",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("mission", a->mission, "mission or instance file")->required();
      sub.add_option("--plan", a->plan,
                     "the route to fly (auvplan-route/1); default: plan it first");
      sub.add_option("--runs", a->runs, "Monte Carlo runs per policy")
          ->check(CLI::Range(1, 1000000))
          ->capture_default_str();
      sub.add_option("--cv", a->cv, "coefficient of variation of leg times (log-normal)")
          ->check(CLI::Range(0.0, 5.0))
          ->capture_default_str();
      sub.add_option("--replan", a->replan, "re-planning policy: waypoint|events|never")
          ->capture_default_str();
      sub.add_option("--event", a->events,
                     "close:A-B@t, slow:A-B*f@t or add:A-B:prio:risk[:dur]@t (repeatable)");
      sub.add_option("--csv", a->csv, "write one line per run here");
      sub.add_option("--initial-time-limit", a->initial_time_limit,
                     "seconds to plan the route flown (without --plan)")
          ->check(seconds_or_none())
          ->capture_default_str();
      sub.add_flag("--no-baseline", a->no_baseline, "do not also run the no-re-planning baseline");
      a->flags.add_to(sub);
      sub.get_option("--threads")->description("Monte Carlo threads (the planner itself uses one)");
      sub.get_option("--time-limit")
          ->description("time limit of each re-plan, seconds (default 0.02)");
      sub.get_option("--iterations")
          ->description("iteration limit of each re-plan (reproducible runs)");
      return [a] {
        retain_freed_memory();  // a long-running re-planning process
        return run_simulate(*a);
      };
    }}};

}  // namespace
}  // namespace auvplan::cli
