#pragma once
// A simple ratio-insertion route, the exact planner's own start when `auto` is missing.

#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::exact {

/// A feasible route built by cheapest-ratio insertion from `seed_route` (the shortest path,
/// or empty for a closed tour: then the best triangle through the start is tried first).
/// `bias` (one factor per node, optional) multiplies each insertion's profit-per-time
/// score, so that an LP solution can steer the choice. `usable` (one flag an edge, optional)
/// restricts the moves to those edges (a branch-and-cut's core: on G2's whole graph the
/// insertions otherwise try every edge). Returns an empty route when nothing feasible is
/// found.
Route greedy_route(const Mission& mission, const Route& seed_route,
                   const std::vector<double>* bias = nullptr,
                   const std::vector<std::uint8_t>* usable = nullptr);

}  // namespace auvplan::exact
