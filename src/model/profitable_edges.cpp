#include "auvplan/model/profitable_edges.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace auvplan {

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

}  // namespace auvplan
