#pragma once
// Tour merging's sub-problem: the mission restricted to the edges some good routes travel,
// widened by the profitable edges (auvplan/model/profitable_edges.hpp).

#include <span>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/profitable_edges.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::merge {

/// The edges any of `routes` travels (each once), as the parent's edge indices, ascending.
std::vector<EdgeIndex> travelled_edges(const Mission& mission, std::span<const Route> routes);

/// `mission` with every edge removed that no route of `routes` travels and `extra` does not
/// name: the same waypoints (indices, tasks), times and budget, so each of the routes, and
/// every route of the result, is a route of `mission` with the same time and weight.
/// InternalError when a leg of a route is not an edge of `mission`, or an extra edge index
/// is out of range.
Mission union_mission(const Mission& mission, std::span<const Route> routes,
                      std::span<const EdgeIndex> extra = {});

}  // namespace auvplan::merge
