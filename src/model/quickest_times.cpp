#include "auvplan/model/quickest_times.hpp"

#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace auvplan {
namespace {

// One Dijkstra: from the start along legs (forward) or from the destination against them.
void run(const Mission& m, bool forward, std::vector<double>& dist, std::vector<NodeIndex>& via) {
  const NodeIndex start = m.start();
  const NodeIndex dest = m.destination();
  const bool closed = m.closed_tour();
  // Forwards nothing re-enters the start; a path leaves its destination never.
  auto blocked = [&](NodeIndex tail, NodeIndex head) {
    if (head == start && (forward || !closed)) return true;
    return !closed && tail == dest;
  };
  // The time spent at a waypoint entered (backwards: at the one left towards the
  // destination; a tour's start, reached again, costs nothing more).
  auto entry = [&](NodeIndex i) {
    return (!forward && closed && i == start) ? 0.0 : m.node_time(i);
  };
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

QuickestTimes quickest_times(const Mission& mission) {
  QuickestTimes q;
  run(mission, true, q.from_start, q.before);
  run(mission, false, q.to_destination, q.after);
  return q;
}

}  // namespace auvplan
