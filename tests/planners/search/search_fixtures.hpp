#pragma once
// Random missions and an exhaustive reference solver for the auto planner's tests.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::search::testing {

struct RandomMissionOptions {
  int waypoints = 7;
  double density = 1.0;  ///< share of pairs joined by an edge
  bool tour = false;     ///< start == destination
  bool edge_tasks = true;
  bool node_tasks = false;
  bool allow_transit = false;
  bool directed = false;       ///< t(i,j) != t(j,i) through a transit-time matrix
  double budget_share = 0.35;  ///< time available as a share of the sum of all leg times / n
};

/// A small random mission: waypoints in a 1 km square, speed 1 m/s, tasks with priority
/// 1..10, risk 1..5, duration 0..60 s.
inline Mission random_mission(std::uint64_t seed, const RandomMissionOptions& o) {
  Rng rng(seed);
  MissionSpec s;
  s.source = "test";
  s.name = "random";
  s.speed = 1.0;
  s.allow_transit = o.allow_transit;
  const int n = o.waypoints;
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = rng.uniform(0.0, 1000.0);
    w.y = rng.uniform(0.0, 1000.0);
    if (o.node_tasks && i != 0) {
      TaskSpec t;
      t.id = fmt::format("n{}", i);
      t.priority = static_cast<double>(rng.between(1, 10));
      t.risk = static_cast<double>(rng.between(1, 5));
      t.duration = rng.uniform(0.0, 60.0);
      w.task = t;
    }
    s.waypoints.push_back(w);
  }
  double total = 0.0;
  int count = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!rng.chance(o.density)) continue;
      EdgeSpec e;
      e.from = fmt::format("w{}", a);
      e.to = fmt::format("w{}", b);
      if (o.edge_tasks) {
        TaskSpec t;
        t.id = fmt::format("e{}_{}", a, b);
        t.priority = static_cast<double>(rng.between(1, 10));
        t.risk = static_cast<double>(rng.between(1, 5));
        t.duration = rng.uniform(0.0, 60.0);
        e.task = t;
      }
      const auto& p = s.waypoints[static_cast<std::size_t>(a)];
      const auto& q = s.waypoints[static_cast<std::size_t>(b)];
      total += std::hypot(p.x - q.x, p.y - q.y);
      ++count;
      s.edges.push_back(e);
    }
  }
  if (o.directed) {
    std::vector<double> tt(static_cast<std::size_t>(n * n), kInfinity);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const auto& p = s.waypoints[static_cast<std::size_t>(a)];
        const auto& q = s.waypoints[static_cast<std::size_t>(b)];
        // A current from west to east: eastward legs quicker.
        const double d = std::hypot(p.x - q.x, p.y - q.y);
        tt[static_cast<std::size_t>(a * n + b)] = d * (q.x > p.x ? 0.7 : 1.4);
      }
    }
    s.transit_time_matrix = tt;
  }
  s.start = "w0";
  s.destination = o.tour ? std::string("w0") : fmt::format("w{}", n - 1);
  s.time_available = std::max(1.0, o.budget_share * total / std::max(1, count) * n);
  return Mission(std::move(s));
}

/// The best weight over every simple route (every choice of transit legs included), by
/// enumeration; -1 when no route fits.
inline double brute_force_weight(const Mission& m, std::vector<NodeIndex>* best_path = nullptr) {
  const auto n = static_cast<NodeIndex>(m.size());
  const NodeIndex s = m.start();
  const NodeIndex d = m.destination();
  std::vector<NodeIndex> path{s};
  std::vector<char> seen(m.size(), 0);
  seen[static_cast<std::size_t>(s)] = 1;
  double best = -1.0;
  auto evaluate = [&] {
    double node_time = 0.0;
    double node_weight = 0.0;
    const std::size_t legs = path.size() - 1;
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (k + 1 == path.size() && m.closed_tour()) break;
      node_time += m.node_time(path[k]);
      node_weight += m.node_weight(path[k]);
    }
    const unsigned masks = m.allow_transit() ? (1U << legs) : 1U;
    for (unsigned mask = 0; mask < masks; ++mask) {
      double time = node_time;
      double weight = node_weight;
      for (std::size_t k = 0; k < legs; ++k) {
        const bool transit = ((mask >> k) & 1U) != 0;
        time += transit ? m.transit_time(path[k], path[k + 1]) : m.leg_time(path[k], path[k + 1]);
        weight += transit ? 0.0 : m.edge_weight(path[k], path[k + 1]);
      }
      if (time <= m.time_available() && weight > best) {
        best = weight;
        if (best_path != nullptr) *best_path = path;
      }
    }
  };
  std::function<void()> dfs = [&] {
    const NodeIndex u = path.back();
    for (NodeIndex v = 0; v < n; ++v) {
      if (!std::isfinite(m.transit_time(u, v)) || !m.has_edge(u, v)) continue;
      if (v == d) {
        if (!m.closed_tour() || path.size() >= 3) {
          path.push_back(v);
          evaluate();
          path.pop_back();
        }
        continue;
      }
      if (seen[static_cast<std::size_t>(v)] != 0) continue;
      seen[static_cast<std::size_t>(v)] = 1;
      path.push_back(v);
      dfs();
      path.pop_back();
      seen[static_cast<std::size_t>(v)] = 0;
    }
  };
  dfs();
  return best;
}

}  // namespace auvplan::search::testing
