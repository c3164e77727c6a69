#pragma once
// Instances for the exact planner's tests: small random missions of every kind, the
// paper-style G1/G2 missions, and a brute-force optimum by enumerating every route.

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::test_exact {

struct RandomKind {
  int n = 6;
  double edge_probability = 0.7;
  bool edge_tasks = true;
  bool node_tasks = false;
  bool closed = false;
  bool allow_transit = false;
  bool asymmetric = false;  ///< a directed transit-time matrix (t_ij != t_ji)
};

inline MissionSpec random_spec(const RandomKind& kind, std::uint64_t seed) {
  Rng rng(seed);
  MissionSpec spec;
  spec.source = fmt::format("<random {}>", seed);
  spec.name = "random";
  spec.speed = 1.0;
  spec.allow_transit = kind.allow_transit;
  for (int i = 0; i < kind.n; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = rng.uniform(0.0, 1000.0);
    w.y = rng.uniform(0.0, 1000.0);
    if (kind.node_tasks && i > 0 && rng.chance(0.8)) {
      w.task = TaskSpec{fmt::format("n{}", i), static_cast<double>(rng.between(0, 10)),
                        rng.uniform(1.0, 5.0), rng.uniform(0.0, 150.0)};
    }
    spec.waypoints.push_back(w);
  }
  spec.start = "w0";
  spec.destination = kind.closed ? "w0" : fmt::format("w{}", kind.n - 1);
  int tasks = 0;
  for (int i = 0; i < kind.n; ++i) {
    for (int j = i + 1; j < kind.n; ++j) {
      if (!rng.chance(kind.edge_probability)) continue;
      EdgeSpec e;
      e.from = spec.waypoints[static_cast<std::size_t>(i)].id;
      e.to = spec.waypoints[static_cast<std::size_t>(j)].id;
      if (kind.edge_tasks && rng.chance(0.85)) {
        e.task = TaskSpec{fmt::format("t{}", tasks++), static_cast<double>(rng.between(0, 10)),
                          rng.uniform(1.0, 5.0), rng.uniform(0.0, 300.0)};
      }
      spec.edges.push_back(e);
    }
  }
  if (kind.asymmetric) {
    const auto n = static_cast<std::size_t>(kind.n);
    std::vector<double> t(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const auto& p = spec.waypoints[i];
        const auto& q = spec.waypoints[j];
        const double d = std::hypot(q.x - p.x, q.y - p.y);
        t[i * n + j] = d * rng.uniform(0.6, 1.6);  // a current helps one way, hinders the other
      }
    }
    spec.transit_time_matrix = std::move(t);
  }
  spec.time_available = rng.uniform(800.0, 3500.0);
  return spec;
}

/// The paper's random graphs (section VI): n waypoints uniform in 10 km x 10 km x 100 m,
/// 98 % of pairs joined, every edge a task (priority 1..10, risk 1..5 %, 60..600 s),
/// 3 m/s, 7 h; start = first waypoint, destination = last.
inline MissionSpec paper_spec(int n, std::uint64_t seed) {
  Rng rng(seed);
  MissionSpec spec;
  spec.source = fmt::format("<paper {}/{}>", n, seed);
  spec.name = "paper";
  spec.speed = 3.0;
  spec.time_available = 25200.0;
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = std::to_string(i + 1);
    w.numeric_id = true;
    w.x = rng.uniform(0.0, 10000.0);
    w.y = rng.uniform(0.0, 10000.0);
    w.z = rng.uniform(0.0, 100.0);
    spec.waypoints.push_back(w);
  }
  spec.start = "1";
  spec.destination = std::to_string(n);
  int tasks = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!rng.chance(0.98)) continue;
      EdgeSpec e;
      e.from = std::to_string(i + 1);
      e.to = std::to_string(j + 1);
      e.task = TaskSpec{fmt::format("t{}", tasks++), static_cast<double>(rng.between(1, 10)),
                        rng.uniform(1.0, 5.0), rng.uniform(60.0, 600.0)};
      spec.edges.push_back(e);
    }
  }
  return spec;
}

/// The best weight over every route (each task-edge leg done or, with allow_transit, not);
/// -infinity when no route fits.
class BruteForce {
 public:
  explicit BruteForce(const Mission& m)
      : m_(m), visited_(m.size(), 0), used_(m.edges().size(), 0) {}

  double solve() {
    best_ = -kInfinity;
    const NodeIndex s = m_.start();
    visited_[static_cast<std::size_t>(s)] = 1;
    dfs(s, 1, m_.node_time(s), m_.node_weight(s));
    return best_;
  }

 private:
  void dfs(NodeIndex u, int count, double time, double weight) {
    const double budget = m_.time_available() * (1.0 + 1e-9);
    for (const NodeIndex v : m_.neighbours(u)) {
      const EdgeIndex e = m_.edge_index(u, v);
      if (used_[static_cast<std::size_t>(e)] != 0) continue;
      const Edge& edge = m_.edge(e);
      const bool closing = m_.closed_tour() && v == m_.start();
      if (!closing && visited_[static_cast<std::size_t>(v)] != 0) continue;
      if (closing && count < 3) continue;
      for (int mode = 0; mode < (m_.allow_transit() && edge.has_task ? 2 : 1); ++mode) {
        const double leg = mode == 0 ? m_.leg_time(u, v) : m_.transit_time(u, v);
        if (!std::isfinite(leg)) continue;
        const double w = mode == 0 ? edge.weight : 0.0;
        double t = time + leg;
        double wt = weight + w;
        if (!closing) {
          t += m_.node_time(v);
          wt += m_.node_weight(v);
        }
        if (t > budget) continue;
        if (v == m_.destination()) {
          best_ = std::max(best_, wt);
          continue;
        }
        visited_[static_cast<std::size_t>(v)] = 1;
        used_[static_cast<std::size_t>(e)] = 1;
        dfs(v, count + 1, t, wt);
        visited_[static_cast<std::size_t>(v)] = 0;
        used_[static_cast<std::size_t>(e)] = 0;
      }
    }
  }

  const Mission& m_;
  std::vector<std::uint8_t> visited_;
  std::vector<std::uint8_t> used_;
  double best_ = -kInfinity;
};

}  // namespace auvplan::test_exact
