#include "greedy.hpp"

#include <algorithm>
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

// Does a leg's task whenever it is worth something; transits otherwise (if allowed). No leg
// (infinite time) without an edge, or on one `usable` (when given) does not flag.
Leg leg_of(const Mission& m, NodeIndex u, NodeIndex v, const std::vector<std::uint8_t>* usable) {
  Leg leg;
  const EdgeIndex e = m.edge_index(u, v);
  if (e == kNoEdge || (usable != nullptr && (*usable)[static_cast<std::size_t>(e)] == 0)) {
    return leg;
  }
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

Route greedy_route(const Mission& m, const Route& seed_route, const std::vector<double>* bias,
                   const std::vector<std::uint8_t>* usable) {
  auto price = [&](NodeIndex u, NodeIndex v) { return leg_of(m, u, v, nullptr); };
  // A leg a move may add: only on a usable edge. The seed's legs stay whatever they are.
  auto new_leg = [&](NodeIndex u, NodeIndex v) { return leg_of(m, u, v, usable); };
  auto has_edge = [&](NodeIndex u, NodeIndex v) { return std::isfinite(new_leg(u, v).time); };
  const auto n = static_cast<NodeIndex>(m.size());
  const NodeIndex s = m.start();
  const double budget = m.time_available();
  std::vector<NodeIndex> nodes = seed_route.nodes;
  if (m.closed_tour() && nodes.size() < 4) {
    // The best feasible triangle s-a-b-s.
    double best = -1.0;
    for (const NodeIndex a : m.neighbours(s)) {
      for (const NodeIndex b : m.neighbours(a)) {
        if (b == s) continue;
        const Leg l1 = new_leg(s, a), l2 = new_leg(a, b), l3 = new_leg(b, s);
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
  auto evaluate = [&](const std::vector<NodeIndex>& r, double& t, double& w) {
    t = 0.0;
    w = 0.0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const bool closing = m.closed_tour() && k + 1 == r.size();
      if (!closing) {
        t += m.node_time(r[k]);
        w += m.node_weight(r[k]);
      }
      if (k > 0) {
        const Leg leg = price(r[k - 1], r[k]);
        t += leg.time;
        w += leg.weight;
      }
    }
  };
  std::vector<std::uint8_t> in_route(static_cast<std::size_t>(n), 0);
  double time = 0.0;
  double weight = 0.0;
  evaluate(nodes, time, weight);
  if (!(time <= budget)) return {};
  for (const NodeIndex v : nodes) in_route[static_cast<std::size_t>(v)] = 1;

  // Cheapest-ratio insertion until nothing more fits.
  auto insert_all = [&](std::vector<NodeIndex>& r, double& t) {
    while (true) {
      double best_score = 0.0;
      NodeIndex best_node = -1;
      std::size_t best_pos = 0;
      double best_dt = 0.0;
      for (NodeIndex k = 0; k < n; ++k) {
        if (in_route[static_cast<std::size_t>(k)] != 0) continue;
        for (std::size_t j = 0; j + 1 < r.size(); ++j) {
          const NodeIndex u = r[j];
          const NodeIndex v = r[j + 1];
          const Leg uk = new_leg(u, k);
          if (!std::isfinite(uk.time)) continue;
          const Leg kv = new_leg(k, v);
          if (!std::isfinite(kv.time)) continue;
          const Leg uv = price(u, v);
          const double dt = uk.time + kv.time + m.node_time(k) - uv.time;
          if (t + dt > budget) continue;
          const double dw = uk.weight + kv.weight + m.node_weight(k) - uv.weight;
          if (dw <= 1e-12) continue;
          double score = dw / std::max(dt, 1e-9);
          if (bias != nullptr) score *= (*bias)[static_cast<std::size_t>(k)];
          if (score > best_score) {
            best_score = score;
            best_node = k;
            best_pos = j + 1;
            best_dt = dt;
          }
        }
      }
      if (best_node < 0) return;
      r.insert(r.begin() + static_cast<std::ptrdiff_t>(best_pos), best_node);
      in_route[static_cast<std::size_t>(best_node)] = 1;
      t += best_dt;
    }
  };

  // Local search: insertion, then 2-opt (shorter for the same weight, or heavier), then
  // drop-and-refill of single nodes, until no move improves.
  constexpr double kEps = 1e-9;
  for (int round = 0; round < 100; ++round) {
    insert_all(nodes, time);
    evaluate(nodes, time, weight);
    bool improved = false;
    for (std::size_t i = 1; i + 1 < nodes.size() && !improved; ++i) {
      for (std::size_t j = i + 1; j + 1 < nodes.size() && !improved; ++j) {
        if (!has_edge(nodes[i - 1], nodes[j]) || !has_edge(nodes[i], nodes[j + 1])) continue;
        std::vector<NodeIndex> r = nodes;
        std::reverse(r.begin() + static_cast<std::ptrdiff_t>(i),
                     r.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        double t2 = 0.0;
        double w2 = 0.0;
        evaluate(r, t2, w2);
        if (!std::isfinite(t2) || t2 > budget) continue;
        if (w2 > weight + kEps || (w2 >= weight - kEps && t2 < time - 1e-6)) {
          nodes = std::move(r);
          time = t2;
          weight = w2;
          improved = true;
        }
      }
    }
    for (std::size_t i = 1; i + 1 < nodes.size() && !improved; ++i) {
      if (!has_edge(nodes[i - 1], nodes[i + 1])) continue;
      if (m.closed_tour() && nodes.size() <= 4) break;
      std::vector<NodeIndex> r = nodes;
      const NodeIndex dropped = r[i];
      r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
      double t2 = 0.0;
      double w2 = 0.0;
      evaluate(r, t2, w2);
      if (!std::isfinite(t2) || t2 > budget) continue;
      in_route[static_cast<std::size_t>(dropped)] = 1;  // not re-inserted by this refill
      insert_all(r, t2);
      evaluate(r, t2, w2);
      if (w2 > weight + kEps && t2 <= budget) {
        nodes = std::move(r);
        time = t2;
        weight = w2;
        improved = true;
      }
      std::fill(in_route.begin(), in_route.end(), 0);
      for (const NodeIndex v : nodes) in_route[static_cast<std::size_t>(v)] = 1;
    }
    if (!improved) break;
  }

  Route route;
  route.nodes = std::move(nodes);
  if (m.allow_transit()) {
    for (std::size_t k = 0; k + 1 < route.nodes.size(); ++k) {
      route.transit.push_back(price(route.nodes[k], route.nodes[k + 1]).transit);
    }
  }
  if (!validate(m, route).ok()) return {};
  return route;
}

}  // namespace auvplan::exact
