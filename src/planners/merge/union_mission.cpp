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

std::vector<EdgeIndex> profitable_edges(const Mission& mission, int per_node, double rate) {
  const auto n = static_cast<NodeIndex>(mission.size());
  std::vector<char> kept(mission.edges().size(), 0);
  std::vector<std::pair<double, EdgeIndex>> legs;
  for (NodeIndex u = 0; u < n; ++u) {
    legs.clear();
    for (const NodeIndex v : mission.neighbours(u)) {
      const double time = std::min(mission.leg_time(u, v), mission.leg_time(v, u));
      if (!std::isfinite(time)) continue;
      const double worth = mission.edge_weight(u, v) + 0.5 * mission.node_weight(v) -
                           rate * (time + 0.5 * mission.node_time(v));
      legs.emplace_back(-worth, mission.edge_index(u, v));
    }
    const auto k = std::min(legs.size(), static_cast<std::size_t>(std::max(0, per_node)));
    std::partial_sort(legs.begin(), legs.begin() + static_cast<std::ptrdiff_t>(k), legs.end());
    for (std::size_t j = 0; j < k; ++j) kept[static_cast<std::size_t>(legs[j].second)] = 1;
  }
  std::vector<EdgeIndex> out;
  for (std::size_t e = 0; e < kept.size(); ++e) {
    if (kept[e] != 0) out.push_back(static_cast<EdgeIndex>(e));
  }
  return out;
}

}  // namespace auvplan::merge
