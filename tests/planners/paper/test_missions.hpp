#pragma once
// Small missions for the paper planners' tests, built in code (no generator dependency).

#include <string>
#include <utility>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::testing {

// prefix + number, spelt out because g++ 12 -O3 warns falsely (-Wrestrict) on
// "literal" + std::string.
inline std::string tag(const char* prefix, std::size_t k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}

/// Waypoints "1".."n" on a 1 km grid, the given 1-based edges, each with a task.
inline MissionSpec graph_spec(int n, const std::vector<std::pair<int, int>>& edges, int start = 1,
                              int destination = 0, double time_available = 1e6) {
  MissionSpec spec;
  spec.source = "<test>";
  spec.name = "test";
  spec.speed = 2.0;
  spec.time_available = time_available;
  spec.start = std::to_string(start);
  spec.destination = std::to_string(destination == 0 ? n : destination);
  for (int i = 1; i <= n; ++i) {
    WaypointSpec w;
    w.id = std::to_string(i);
    w.numeric_id = true;
    w.x = 1000.0 * ((i - 1) % 5);
    w.y = 1000.0 * ((i - 1) / 5);
    w.z = 10.0;
    spec.waypoints.push_back(w);
  }
  int k = 0;
  for (const auto& [a, b] : edges) {
    EdgeSpec e;
    e.from = std::to_string(a);
    e.to = std::to_string(b);
    e.task = TaskSpec{tag("t", static_cast<std::size_t>(k)), 1.0 + (k % 7), 1.0 + (k % 5),
                      60.0 * (k % 3)};
    ++k;
    spec.edges.push_back(e);
  }
  return spec;
}

struct RandomMissionOptions {
  int nodes = 20;
  int edges = 60;  ///< capped at n(n-1)/2
  double time_available = 25200.0;
  double box = 10000.0;        ///< metres, square; depth box 100 m
  bool closed = false;         ///< start == destination
  bool node_tasks = false;     ///< some waypoints carry tasks too
  double transit_share = 0.0;  ///< fraction of edges without a task
};

/// A paper-style random mission (section VI): waypoints uniform in the box, edges drawn
/// uniformly among all pairs, priorities 1-10, risks 1-20 %, durations 60-600 s, 3 m/s.
inline MissionSpec random_spec(std::uint64_t seed, const RandomMissionOptions& o = {}) {
  Rng rng(seed);
  MissionSpec spec;
  spec.source = "<random>";
  spec.name = tag("random-", seed);
  spec.speed = 3.0;
  spec.time_available = o.time_available;
  spec.start = "1";
  spec.destination = o.closed ? "1" : std::to_string(o.nodes);
  for (int i = 1; i <= o.nodes; ++i) {
    WaypointSpec w;
    w.id = std::to_string(i);
    w.x = rng.uniform(0.0, o.box);
    w.y = rng.uniform(0.0, o.box);
    w.z = rng.uniform(0.0, 100.0);
    if (o.node_tasks && rng.chance(0.3)) {
      w.task =
          TaskSpec{tag("n", static_cast<std::size_t>(i)), static_cast<double>(rng.between(1, 10)),
                   rng.uniform(1, 20), rng.uniform(60, 300)};
    }
    spec.waypoints.push_back(w);
  }
  std::vector<std::pair<int, int>> pairs;
  for (int a = 1; a <= o.nodes; ++a) {
    for (int b = a + 1; b <= o.nodes; ++b) pairs.emplace_back(a, b);
  }
  rng.shuffle(std::span(pairs));
  const auto m = std::min<std::size_t>(static_cast<std::size_t>(o.edges), pairs.size());
  for (std::size_t k = 0; k < m; ++k) {
    EdgeSpec e;
    e.from = std::to_string(pairs[k].first);
    e.to = std::to_string(pairs[k].second);
    if (!rng.chance(o.transit_share)) {
      e.task = TaskSpec{tag("e", k), static_cast<double>(rng.between(1, 10)),
                        rng.uniform(1.0, 20.0), rng.uniform(60.0, 600.0)};
    }
    spec.edges.push_back(e);
  }
  return spec;
}

}  // namespace auvplan::testing
