#pragma once
// Re-planning underway: from a mission and its state, the residual mission (what is left
// to decide), a plan for it warm-started from the previous route, and the stitched route
// of the whole mission (docs/replanning.md).

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/mission_state.hpp"
#include "auvplan/model/route.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

/// Wall seconds of the phases of one re-plan (benchmarks; they add up to about the total).
struct ReplanPhases {
  double update = 0.0;         ///< the state applied: index, updated spec and Mission
  double prefix = 0.0;         ///< the executed part resolved and checked
  double residual = 0.0;       ///< the residual spec and Mission
  double repair = 0.0;         ///< repair of the previous route
  double planner = 0.0;        ///< the planner (warm-started)
  double finish = 0.0;         ///< validation, stitching
  double planner_cpu = 0.0;    ///< CPU seconds of the calling thread in the planner
  double planner_limit = 0.0;  ///< seconds the planner was given (0: no limit, or skipped)
};

/// What a state means for a mission, resolved and checked against it.
struct ResolvedState {
  /// The mission as it is now: the state's added, changed and slowed tasks/edges, its new
  /// destination and time available; nothing removed (the executed part stays valid in it).
  /// When the state changes none of these it is the resolved mission itself (not owned:
  /// that mission must outlive this state).
  std::shared_ptr<const Mission> updated;
  /// What is left: start = current waypoint, time_available = time left, done/cancelled
  /// tasks removed (their edges stay, as transit), closed edges removed, and every waypoint
  /// already visited (but the current one and the destination) cut off from all its edges,
  /// so that the whole mission keeps the paper's no-repeated-waypoint/edge criteria.
  /// Waypoint indices are the same as in `updated` and in the original mission.
  std::shared_ptr<const Mission> residual;
  Route prefix;                     ///< executed waypoints, start first, current waypoint last
  NodeIndex current = 0;            ///< where re-planning starts (the edge's end when on one)
  double elapsed_at_current = 0.0;  ///< state elapsed + the time to finish the current edge
  double time_left = 0.0;           ///< residual budget (may be <= 0: nothing feasible)
  bool finished = false;            ///< the destination has been reached: nothing to plan
  ReplanPhases phases;              ///< update, prefix and residual filled in
};

/// Resolves `state` against `mission`. `previous` (optional) supplies the executed part
/// when the state has no "visited" list. InputError (source and JSON path of the state)
/// for unknown ids/edges/tasks or an executed part that is not a path of the mission.
ResolvedState resolve_state(const Mission& mission, const MissionState& state,
                            const std::optional<Route>& previous = std::nullopt);

/// Makes a feasible residual route from the previous route's remaining part: drops what
/// can no longer be done, bridges closed edges by shortest paths, trims to the time left,
/// then greedily inserts profitable waypoints. Falls back to the fastest path to the
/// destination; the result may be infeasible only when no route fits at all.
Route repair_route(const Mission& residual, const std::optional<Route>& previous_suffix,
                   const StopCondition& stop);

/// Throws PlannerOptionError unless replan() can run planner `name` with `params`: "repair"
/// (which takes no parameters) or a registered one whose parameters parse (checked up front
/// by the service: its default planner at start, a plan request's before it runs).
void check_replan_planner(const std::string& name, const PlannerParams& params = {});

struct ReplanOptions {
  /// A registered planner (make_planner) run on the residual mission with the repaired
  /// previous route as warm start, or "repair": the built-in repair only.
  std::string planner = "auto";
  PlannerParams params;
  SolveOptions solve;  ///< seed, threads, cost, verbose (warm_start is set by replan)
};

struct ReplanResult {
  ResolvedState state;
  Route residual_route;           ///< in the residual mission (same waypoint indices)
  Route route;                    ///< the whole mission: prefix + residual route
  SolveResult solve;              ///< the planner's own result (planner "repair": the repair)
  bool feasible = false;          ///< residual route passes validate(residual)
  double collected_weight = 0.0;  ///< weight of the executed part (in the original mission)
  double planned_weight = 0.0;    ///< weight of the residual route
  double planned_finish = 0.0;    ///< elapsed_at_current + residual travel time
  ValidationReport residual_report;
  ValidationReport route_report;  ///< the whole route against the updated mission
  double seconds = 0.0;           ///< wall time of resolve + repair + planner
  ReplanPhases phases;            ///< where `seconds` went
};

/// Resolves the state, repairs the previous route, runs the planner, stitches.
/// Throws InternalError when a planner returns a route its mission's validator rejects.
ReplanResult replan(const Mission& mission, const MissionState& state,
                    const std::optional<Route>& previous, const StopCondition& stop,
                    const ReplanOptions& options);

/// The remaining part of `route` from waypoint `from` on (empty when `from` is not on it).
std::optional<Route> route_suffix(const Route& route, NodeIndex from);

}  // namespace auvplan

namespace auvplan {

/// The whole-mission route as auvplan-route/1 (metrics against the updated mission) plus a
/// "replan" section: current waypoint, times, residual route, weights, planner, status.
/// It reads back with route_from_json as the next re-plan's previous route.
nlohmann::json replan_result_to_json(const ReplanResult& r, std::uint64_t seed);

}  // namespace auvplan
