// auvplan solve MISSION: plan a route and write it as auvplan-route/1.

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "auvplan/env/prepare.hpp"
#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct SolveArgs {
  std::string mission;
  std::string out;
  PlannerFlags flags;
  bool quiet = false;
};

// Fails before planning (not after minutes of it) when the route cannot be written.
void check_writable(const std::string& out) {
  if (out.empty()) return;
  const std::filesystem::path dir = std::filesystem::absolute(out).parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw IoError(out + ": cannot write: folder " + dir.string() + " does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw IoError(out + ": cannot write: folder " + dir.string() + " is not writable");
  }
}

int run_solve(const SolveArgs& a) {
  check_writable(a.out);
  EnvironmentReport environment;
  const Mission mission = load_problem(a.mission, environment);
  if (!a.quiet) {
    for (const auto& note : environment.notes) std::cerr << "environment: " << note << "\n";
  }
  const SolveResult result = run_planner(mission, a.flags);
  const RouteMetrics m = evaluate(mission, result.route, a.flags.cost);
  if (result.found_feasible && !m.feasible) {
    throw InternalError(fmt::format("planner {} returned a route the validator rejects: {}",
                                    result.planner, validate(mission, result.route).summary()));
  }
  if (!a.out.empty()) {
    write_file_atomic(a.out, solve_result_to_json(mission, result, m, a.flags.seed).dump(2) + "\n");
  }
  if (!a.quiet) {
    std::cout << fmt::format("mission {} ({} waypoints, {} edges)\n", mission.name(),
                             mission.size(), mission.edges().size());
    std::cout << metrics_table(mission, &result, m);
    if (result.best_cost_route && !(*result.best_cost_route == result.route)) {
      const RouteMetrics bc = evaluate(mission, *result.best_cost_route, a.flags.cost);
      std::cout << fmt::format("  {:<16} {} (cost {:.5f}, {:.1f} s, {})\n", "best-cost route",
                               route_ids(mission, *result.best_cost_route), bc.cost, bc.travel_time,
                               bc.feasible ? "feasible" : "infeasible");
    }
  }
  if (!result.found_feasible) {
    std::cerr << "auvplan: no feasible route found (" << to_string(result.status) << ")\n";
    return kNoFeasibleRoute;
  }
  return kOk;
}

const CommandRegistration registration{
    Command{"solve", "plan a route for a mission (JSON, OPLib or Tsiligirides file)",
            [](CLI::App& sub) -> std::function<int()> {
              auto args = std::make_shared<SolveArgs>();
              sub.add_option("mission", args->mission, "mission or instance file")->required();
              sub.add_option("--out,-o", args->out, "write the route (auvplan-route/1 JSON) here");
              sub.add_flag("--quiet,-q", args->quiet, "print nothing but errors");
              args->flags.add_to(sub);
              add_cpu_time_flag(sub, args->flags.cpu_time);
              return [args] { return run_solve(*args); };
            }}};

}  // namespace
}  // namespace auvplan::cli
