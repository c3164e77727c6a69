#include "planners/search/construct.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

namespace auvplan::search {
namespace {

std::uint8_t quick_mode(const LegTable& t, NodeIndex a, NodeIndex b) {
  if (t.has_choice(a, b)) return kTransit;
  return t.default_mode(a, b);
}

double quick_time(const LegTable& t, NodeIndex a, NodeIndex b) {
  return t.time(a, b, quick_mode(t, a, b));
}

double total_time(const LegTable& t, const StartRoute& s) {
  if (s.nodes.empty()) return kInfinity;
  double time = t.node_time(s.nodes[0]);
  for (std::size_t p = 0; p + 1 < s.nodes.size(); ++p) {
    time += t.time(s.nodes[p], s.nodes[p + 1], s.modes[p]);
    if (p + 2 < s.nodes.size() || !t.closed_tour()) time += t.node_time(s.nodes[p + 1]);
  }
  return time;
}

void set_quick_modes(const LegTable& t, StartRoute& s) {
  s.modes.resize(s.nodes.empty() ? 0 : s.nodes.size() - 1);
  for (std::size_t p = 0; p + 1 < s.nodes.size(); ++p) {
    s.modes[p] = quick_mode(t, s.nodes[p], s.nodes[p + 1]);
  }
  s.time = total_time(t, s);
}

/// Quickest path from -> to (task times of the waypoints entered included, `to`'s only if
/// count_target), never entering `to` early and never using the edge {skip_a, skip_b}.
std::vector<NodeIndex> dijkstra(const Mission& mission, const LegTable& t, NodeIndex from,
                                NodeIndex to, NodeIndex skip_a, NodeIndex skip_b, bool count_target,
                                double& length) {
  const std::size_t n = mission.size();
  std::vector<double> dist(n, kInfinity);
  std::vector<NodeIndex> parent(n, -1);
  using Item = std::pair<double, NodeIndex>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[static_cast<std::size_t>(from)] = 0.0;
  heap.emplace(0.0, from);
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    if (u == to) break;
    for (const NodeIndex v : mission.neighbours(u)) {
      if ((u == skip_a && v == skip_b) || (u == skip_b && v == skip_a)) continue;
      const double step = quick_time(t, u, v) + ((v != to || count_target) ? t.node_time(v) : 0.0);
      const double nd = d + step;
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        parent[static_cast<std::size_t>(v)] = u;
        heap.emplace(nd, v);
      }
    }
  }
  length = dist[static_cast<std::size_t>(to)];
  std::vector<NodeIndex> path;
  if (length == kInfinity) return path;
  for (NodeIndex v = to; v != -1; v = parent[static_cast<std::size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

StartRoute quickest_route(const Mission& mission, const LegTable& t) {
  StartRoute best;
  const NodeIndex s = t.start();
  const NodeIndex d = t.destination();
  if (!t.closed_tour()) {
    if (t.usable(s, d)) {
      best.nodes = {s, d};
      set_quick_modes(t, best);
      if (best.time <= t.budget()) return best;
    }
    double length = 0.0;
    std::vector<NodeIndex> path = dijkstra(mission, t, s, d, -1, -1, true, length);
    if (!path.empty()) {
      best.nodes = std::move(path);
      set_quick_modes(t, best);
    }
    best.quickest = true;
    return best;
  }
  // Closed tour: at least three legs (a tour s-a-s would travel one edge twice).
  for (const NodeIndex a : mission.neighbours(s)) {
    for (const NodeIndex b : mission.neighbours(a)) {
      if (b == s || !t.usable(b, s)) continue;
      const double time = t.node_time(s) + quick_time(t, s, a) + t.node_time(a) +
                          quick_time(t, a, b) + t.node_time(b) + quick_time(t, b, s);
      if (time < best.time) {
        best.nodes = {s, a, b, s};
        best.time = time;
      }
    }
  }
  if (!best.nodes.empty()) {
    set_quick_modes(t, best);
    if (best.time <= t.budget()) return best;
  }
  for (const NodeIndex a : mission.neighbours(s)) {
    double length = 0.0;
    const std::vector<NodeIndex> path = dijkstra(mission, t, a, s, s, a, false, length);
    if (path.size() < 3) continue;
    const double time = t.node_time(s) + quick_time(t, s, a) + t.node_time(a) + length;
    if (time < best.time) {
      best.nodes.assign(1, s);
      best.nodes.insert(best.nodes.end(), path.begin(), path.end());
      best.time = time;
    }
  }
  if (!best.nodes.empty()) set_quick_modes(t, best);
  best.quickest = true;
  return best;
}

std::optional<StartRoute> salvage(const Mission& mission, const LegTable& t,
                                  const Route& previous) {
  const NodeIndex s = t.start();
  const NodeIndex d = t.destination();
  const auto n = static_cast<NodeIndex>(mission.size());
  std::vector<char> used(mission.size(), 0);
  StartRoute out;
  out.nodes.push_back(s);
  used[static_cast<std::size_t>(s)] = 1;
  used[static_cast<std::size_t>(d)] = 1;
  std::vector<std::uint8_t> flags;  // transit flag of the leg into each kept node
  for (std::size_t k = 0; k < previous.nodes.size(); ++k) {
    const NodeIndex v = previous.nodes[k];
    if (v < 0 || v >= n || used[static_cast<std::size_t>(v)] != 0) continue;
    if (!t.usable(out.nodes.back(), v)) continue;
    const bool same_leg = k > 0 && previous.nodes[k - 1] == out.nodes.back();
    flags.push_back(same_leg && previous.is_transit(k - 1) ? 1 : 0);
    out.nodes.push_back(v);
    used[static_cast<std::size_t>(v)] = 1;
  }
  // Close at the destination, dropping trailing waypoints that have no leg to it.
  while (out.nodes.size() > 1 && !t.usable(out.nodes.back(), d)) {
    out.nodes.pop_back();
    flags.pop_back();
  }
  if (!t.usable(out.nodes.back(), d)) return std::nullopt;
  const bool ends_same = !previous.nodes.empty() && previous.nodes.size() >= 2 &&
                         previous.nodes[previous.nodes.size() - 2] == out.nodes.back() &&
                         previous.nodes.back() == d;
  flags.push_back(ends_same && previous.is_transit(previous.nodes.size() - 2) ? 1 : 0);
  out.nodes.push_back(d);
  if (t.closed_tour() && out.nodes.size() < 4) return std::nullopt;
  if (!t.closed_tour() && out.nodes.size() < 2) return std::nullopt;
  out.modes.resize(out.nodes.size() - 1);
  for (std::size_t p = 0; p + 1 < out.nodes.size(); ++p) {
    const NodeIndex a = out.nodes[p];
    const NodeIndex b = out.nodes[p + 1];
    out.modes[p] = t.has_choice(a, b) ? static_cast<std::uint8_t>(flags[p] != 0 ? kTransit : kTask)
                                      : t.default_mode(a, b);
  }
  out.time = total_time(t, out);
  return out;
}

}  // namespace auvplan::search
