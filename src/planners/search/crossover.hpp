#pragma once
// Recombination of two routes for the auto planner's elite pool: one-point crossover at a
// waypoint both routes visit (the head of one, the tail of the other), waypoints already
// visited skipped, legs that do not exist bridged by skipping.

#include "auvplan/model/rng.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/search_route.hpp"

namespace auvplan::search {

/// Writes the child of `a` and `b` into `child`; false when they share no interior
/// waypoint or no valid child could be formed. The child may be over time (repair it).
bool crossover(const LegTable& table, const SearchRoute& a, const SearchRoute& b, Rng& rng,
               std::vector<NodeIndex>& scratch, SearchRoute& child);

}  // namespace auvplan::search
