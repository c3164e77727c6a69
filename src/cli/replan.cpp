// auvplan replan MISSION --state STATE: re-plan a mission underway (docs/replanning.md).

#include "auvplan/replan/replan.hpp"

#include <fmt/format.h>

#include <iostream>

#include "auvplan/io/files.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/load/load.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct ReplanArgs {
  std::string mission;
  std::string state;
  std::string previous;
  std::string out;
  PlannerFlags flags;
  bool quiet = false;
};

int run_replan(const ReplanArgs& a) {
  const Mission mission = load_problem(a.mission);
  const MissionState state = read_state_json(a.state);
  std::optional<Route> previous;
  if (!a.previous.empty()) previous = read_route_json(a.previous, mission);
  ReplanOptions options;
  options.planner = a.flags.planner;
  options.params = a.flags.planner_params();
  options.solve = a.flags.options();
  const ReplanResult r = replan(mission, state, previous, a.flags.stop(), options);
  if (!a.out.empty())
    write_file_atomic(a.out, replan_result_to_json(r, a.flags.seed).dump(2) + "\n");
  if (!a.quiet) {
    const Mission& res = *r.state.residual;
    std::cout << fmt::format("mission {}: at \"{}\" after {:.1f} s, {:.1f} s left{}\n",
                             mission.name(), res.waypoint(r.state.current).id,
                             r.state.elapsed_at_current, r.state.time_left,
                             r.state.finished ? " (destination reached)" : "");
    std::cout << fmt::format("  {:<16} {}\n", "executed", route_ids(mission, r.state.prefix));
    std::cout << fmt::format("  {:<16} {}\n", "new plan", route_ids(mission, r.residual_route));
    std::cout << fmt::format("  {:<16} {:.4f} collected + {:.4f} planned = {:.4f}\n", "weight",
                             r.collected_weight, r.planned_weight,
                             r.collected_weight + r.planned_weight);
    std::cout << fmt::format("  {:<16} {:.1f} s of {:.1f} s\n", "planned finish", r.planned_finish,
                             r.state.updated->time_available());
    std::cout << fmt::format("  {:<16} {} ({}), {:.2f} ms\n", "planner", r.solve.planner,
                             to_string(r.solve.status), r.seconds * 1e3);
  }
  if (!r.feasible) {
    std::cerr << "auvplan: no feasible residual route: " << r.residual_report.summary() << "\n";
    return kNoFeasibleRoute;
  }
  return kOk;
}

const CommandRegistration registration{Command{
    "replan", "re-plan a mission underway from its state (auvplan-state/1)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ReplanArgs>();
      sub.add_option("mission", args->mission, "mission or instance file")->required();
      sub.add_option("--state,-s", args->state, "mission state (auvplan-state/1 JSON)")->required();
      sub.add_option("--previous,-p", args->previous,
                     "the route being flown (auvplan-route/1): warm start and executed part");
      sub.add_option("--out,-o", args->out, "write the whole-mission route (auvplan-route/1) here");
      sub.add_flag("--quiet,-q", args->quiet, "print nothing but errors");
      args->flags.add_to(sub);
      sub.get_option("--planner")
          ->description(
              "planner run on the residual mission, or \"repair\" (built-in repair only)");
      return [args] { return run_replan(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
