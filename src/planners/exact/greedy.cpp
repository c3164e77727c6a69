#include "greedy.hpp"

#include <cmath>
#include <vector>

#include "auvplan/eval/validator.hpp"

namespace auvplan::exact {
namespace {

struct Leg {
  double time = kInfinity;
  double weight = 0.0;
  std::uint8_t transit = 0;
};

// Does a leg's task whenever it is worth something; transits otherwise (if allowed).
Leg price(const Mission& m, NodeIndex u, NodeIndex v) {
  Leg leg;
  const EdgeIndex e = m.edge_index(u, v);
  if (e == kNoEdge) return leg;
  const Edge& edge = m.edge(e);
  if (!m.allow_transit() || (edge.has_task && edge.weight > 0.0)) {
    leg.time = m.leg_time(u, v);
    leg.weight = edge.weight;
  } else {
    leg.time = m.transit_time(u, v);
    leg.transit = edge.has_task ? 1 : 0;
  }
  return leg;
}

}  // namespace

Route greedy_route(const Mission& m, const Route& seed_route) {
  const auto n = static_cast<NodeIndex>(m.size());
  const NodeIndex s = m.start();
  const double budget = m.time_available();
  std::vector<NodeIndex> nodes = seed_route.nodes;
  if (m.closed_tour()) {
    // The best feasible triangle s-a-b-s.
    double best = -1.0;
    for (const NodeIndex a : m.neighbours(s)) {
      for (const NodeIndex b : m.neighbours(a)) {
        if (b == s) continue;
        const Leg l1 = price(m, s, a), l2 = price(m, a, b), l3 = price(m, b, s);
        const double t =
            m.node_time(s) + m.node_time(a) + m.node_time(b) + l1.time + l2.time + l3.time;
        const double w = m.node_weight(s) + m.node_weight(a) + m.node_weight(b) + l1.weight +
                         l2.weight + l3.weight;
        if (t <= budget && w > best) {
          best = w;
          nodes = {s, a, b, s};
        }
      }
    }
  }
  if (nodes.size() < 2) return {};
  std::vector<std::uint8_t> in_route(static_cast<std::size_t>(n), 0);
  double time = 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const bool closing = m.closed_tour() && k + 1 == nodes.size();
    if (!closing) time += m.node_time(nodes[k]);
    in_route[static_cast<std::size_t>(nodes[k])] = 1;
    if (k > 0) time += price(m, nodes[k - 1], nodes[k]).time;
  }
  if (!(time <= budget)) return {};

  while (true) {
    double best_score = 0.0;
    NodeIndex best_node = -1;
    std::size_t best_pos = 0;
    double best_dt = 0.0;
    for (NodeIndex k = 0; k < n; ++k) {
      if (in_route[static_cast<std::size_t>(k)] != 0) continue;
      for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
        const NodeIndex u = nodes[j];
        const NodeIndex v = nodes[j + 1];
        const Leg uk = price(m, u, k);
        if (!std::isfinite(uk.time)) continue;
        const Leg kv = price(m, k, v);
        if (!std::isfinite(kv.time)) continue;
        const Leg uv = price(m, u, v);
        const double dt = uk.time + kv.time + m.node_time(k) - uv.time;
        if (time + dt > budget) continue;
        const double dw = uk.weight + kv.weight + m.node_weight(k) - uv.weight;
        if (dw <= 1e-12) continue;
        const double score = dw / std::max(dt, 1e-9);
        if (score > best_score) {
          best_score = score;
          best_node = k;
          best_pos = j + 1;
          best_dt = dt;
        }
      }
    }
    if (best_node < 0) break;
    nodes.insert(nodes.begin() + static_cast<std::ptrdiff_t>(best_pos), best_node);
    in_route[static_cast<std::size_t>(best_node)] = 1;
    time += best_dt;
  }

  Route route;
  route.nodes = std::move(nodes);
  if (m.allow_transit()) {
    for (std::size_t k = 0; k + 1 < route.nodes.size(); ++k) {
      route.transit.push_back(price(m, route.nodes[k], route.nodes[k + 1]).transit);
    }
  }
  if (!validate(m, route).ok()) return {};
  return route;
}

}  // namespace auvplan::exact
