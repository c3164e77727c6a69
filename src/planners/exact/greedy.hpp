#pragma once
// A simple ratio-insertion route, the exact planner's own start when `auto` is missing.

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::exact {

/// A feasible route built by cheapest-ratio insertion from `seed_route` (the shortest path,
/// or empty for a closed tour: then the best triangle through the start is tried first).
/// Returns an empty route when nothing feasible is found.
Route greedy_route(const Mission& mission, const Route& seed_route);

}  // namespace auvplan::exact
