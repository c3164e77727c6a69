#pragma once
// The edges most worth travelling at each waypoint: what tour merging widens its unions by
// and where the exact planner's root LP starts on dense graphs.

#include <vector>

#include "auvplan/model/mission.hpp"

namespace auvplan {

/// Each waypoint's `per_node` most profitable edges (ascending, each once): an edge u-v is
/// worth its weight minus `rate` times its time (the quicker direction, its task done),
/// the waypoint task of v counted half (as the search's profit-ranked candidate lists).
std::vector<EdgeIndex> profitable_edges(const Mission& mission, int per_node, double rate);

}  // namespace auvplan
