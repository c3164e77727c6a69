#include "auvplan/planners/search/leg_table.hpp"

#include <algorithm>

namespace auvplan::search {
namespace {

// Quickest times from `source` to every waypoint (to: towards it, on reversed legs), by a
// dense O(n^2) Dijkstra over the quicker mode of every leg; node times are left out (a
// lower bound is all reachable() needs).
std::vector<double> quickest_times(std::size_t n, std::size_t source, bool to, const double* leg,
                                   const double* transit, bool allow_transit) {
  std::vector<double> dist(n, kInfinity);
  std::vector<char> done(n, 0);
  dist[source] = 0.0;
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t u = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v] == 0 && dist[v] < kInfinity && (u == n || dist[v] < dist[u])) u = v;
    }
    if (u == n) break;
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v] != 0) continue;
      const std::size_t k = to ? v * n + u : u * n + v;
      const double t = allow_transit ? std::min(leg[k], transit[k]) : leg[k];
      if (dist[u] + t < dist[v]) dist[v] = dist[u] + t;
    }
  }
  return dist;
}

}  // namespace

LegTable::LegTable(const Mission& mission)
    : n_(mission.size()),
      start_(mission.start()),
      destination_(mission.destination()),
      allow_transit_(mission.allow_transit()),
      // Our sums run in another order than the validator's; stay well inside its tolerance.
      budget_(mission.time_available() * (1.0 + 1e-11)),
      leg_(mission.leg_time_matrix().data().data()),
      transit_(mission.transit_time_matrix().data().data()),
      weight_(mission.edge_weight_matrix().data().data()) {
  node_weight_.resize(n_);
  node_time_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    node_weight_[i] = mission.node_weight(static_cast<NodeIndex>(i));
    node_time_[i] = mission.node_time(static_cast<NodeIndex>(i));
  }
  const auto s = static_cast<std::size_t>(start_);
  const auto d = static_cast<std::size_t>(destination_);
  const std::vector<double> from = quickest_times(n_, s, false, leg_, transit_, allow_transit_);
  const std::vector<double> to = quickest_times(n_, d, true, leg_, transit_, allow_transit_);
  reachable_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    reachable_[i] = i == s || i == d || from[i] + node_time_[i] + to[i] <= budget_ ? 1 : 0;
  }
}

}  // namespace auvplan::search
