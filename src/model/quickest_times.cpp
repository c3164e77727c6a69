#include "auvplan/model/quickest_times.hpp"

#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace auvplan {
namespace {

// A leg no route travels: into a path's start, out of a path's destination.
bool off_route(const Mission& m, NodeIndex tail, NodeIndex head) {
  return !m.closed_tour() && (head == m.start() || tail == m.destination());
}

// The time spent at a waypoint a leg enters (a tour's start, reached again, costs nothing).
double entry_time(const Mission& m, NodeIndex i) {
  return (m.closed_tour() && i == m.start()) ? 0.0 : m.node_time(i);
}

// One Dijkstra: from the start along legs (forward) or from the destination against them.
void run(const Mission& m, bool forward, const std::vector<std::uint8_t>* usable,
         std::vector<double>& dist, std::vector<NodeIndex>& via) {
  const NodeIndex start = m.start();
  const NodeIndex dest = m.destination();
  // Forwards nothing re-enters the start (a tour's return is the backward run's part).
  auto blocked = [&](NodeIndex tail, NodeIndex head) {
    return (forward && head == start) || off_route(m, tail, head);
  };
  // Forwards the start's own time counts as well; backwards the time of the waypoint left
  // towards the destination.
  auto entry = [&](NodeIndex i) { return forward ? m.node_time(i) : entry_time(m, i); };
  const std::size_t n = m.size();
  dist.assign(n, kInfinity);
  via.assign(n, -1);
  const NodeIndex source = forward ? start : dest;
  using Item = std::pair<double, NodeIndex>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[static_cast<std::size_t>(source)] = forward ? entry(source) : 0.0;
  heap.push({dist[static_cast<std::size_t>(source)], source});
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    for (const NodeIndex v : m.neighbours(u)) {
      const NodeIndex tail = forward ? u : v;
      const NodeIndex head = forward ? v : u;
      if (blocked(tail, head)) continue;
      if (usable != nullptr && (*usable)[static_cast<std::size_t>(m.edge_index(u, v))] == 0) {
        continue;
      }
      const double leg = m.allow_transit() ? m.transit_time(tail, head) : m.leg_time(tail, head);
      if (!std::isfinite(leg)) continue;
      const double nd = d + leg + (forward ? entry(v) : entry(u));
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        via[static_cast<std::size_t>(v)] = u;
        heap.push({nd, v});
      }
    }
  }
}

}  // namespace

bool QuickestTimes::may_travel(const Mission& m, NodeIndex i, NodeIndex j, double time,
                               double budget) const {
  if (off_route(m, i, j) || !std::isfinite(time)) return false;
  return from_start[static_cast<std::size_t>(i)] + time + entry_time(m, j) +
             to_destination[static_cast<std::size_t>(j)] <=
         budget;
}

QuickestTimes quickest_times(const Mission& mission, const std::vector<std::uint8_t>* usable) {
  QuickestTimes q;
  run(mission, true, usable, q.from_start, q.before);
  run(mission, false, usable, q.to_destination, q.after);
  return q;
}

}  // namespace auvplan
