#pragma once
// The auvplan-route/1 JSON format (docs/formats.md).

#include <nlohmann/json.hpp>
#include <string>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

inline constexpr const char* kRouteFormat = "auvplan-route/1";

/// The JSON id of waypoint i as the mission gave it (integer or string).
nlohmann::json waypoint_id_json(const Mission& mission, NodeIndex i);

/// A route document: format, mission, route ids, transit_legs, metrics.
nlohmann::json route_to_json(const Mission& mission, const Route& route,
                             const RouteMetrics& metrics);

/// route_to_json plus the planner's status, bound, seed, time and convergence curve.
nlohmann::json solve_result_to_json(const Mission& mission, const SolveResult& result,
                                    const RouteMetrics& metrics, std::uint64_t seed);

/// Reads a route document against a mission (ids must exist in it).
Route route_from_json(const nlohmann::json& doc, const Mission& mission, const std::string& source);
Route read_route_json(const std::string& path, const Mission& mission);

/// InputError naming `source` and "$.route[k]" (one line) for the first leg into route
/// position k that cannot be flown in `mission` (unusable_leg, which names the mission's
/// file): `auvplan export` and `plot` refuse such a route read by route_from_json.
void check_route_legs(const Route& route, const Mission& mission, const std::string& source);

}  // namespace auvplan
