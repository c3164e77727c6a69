#include "auvplan/planners/merge/union_mission.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "auvplan/model/errors.hpp"

namespace auvplan::merge {

std::vector<EdgeIndex> travelled_edges(const Mission& mission, std::span<const Route> routes) {
  std::vector<char> used(mission.edges().size(), 0);
  for (const Route& route : routes) {
    for (std::size_t k = 0; k + 1 < route.nodes.size(); ++k) {
      const EdgeIndex e = mission.edge_index(route.nodes[k], route.nodes[k + 1]);
      if (e == kNoEdge) {
        throw InternalError(fmt::format("tour merging: leg {} -> {} is not an edge", route.nodes[k],
                                        route.nodes[k + 1]));
      }
      used[static_cast<std::size_t>(e)] = 1;
    }
  }
  std::vector<EdgeIndex> out;
  for (std::size_t e = 0; e < used.size(); ++e) {
    if (used[e] != 0) out.push_back(static_cast<EdgeIndex>(e));
  }
  return out;
}

Mission union_mission(const Mission& mission, std::span<const Route> routes,
                      std::span<const EdgeIndex> extra) {
  MissionEdit edit;
  edit.removed_edges.assign(mission.edges().size(), 1);
  for (const EdgeIndex e : travelled_edges(mission, routes)) {
    edit.removed_edges[static_cast<std::size_t>(e)] = 0;
  }
  for (const EdgeIndex e : extra) {
    if (e < 0 || static_cast<std::size_t>(e) >= edit.removed_edges.size()) {
      throw InternalError(fmt::format("tour merging: edge {} is not an edge of the mission", e));
    }
    edit.removed_edges[static_cast<std::size_t>(e)] = 0;
  }
  return Mission(mission, edit);
}

}  // namespace auvplan::merge
