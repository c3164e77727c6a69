#pragma once
// Random small missions for property tests: 3-12 waypoints, random edges and tasks, random
// budgets, sometimes a closed tour, sometimes allow_transit, sometimes waypoint tasks.

#include <cstdint>
#include <string>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::testing {

inline MissionSpec random_mission_spec(std::uint64_t seed) {
  Rng rng(seed);
  MissionSpec s;
  s.source = "random-" + std::to_string(seed);
  s.name = s.source;
  s.speed = rng.uniform(0.5, 3.0);
  const auto n = static_cast<int>(rng.between(3, 12));
  const bool node_tasks = rng.chance(0.3);
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = std::to_string(i + 1);
    w.numeric_id = rng.chance(0.5);
    w.x = rng.uniform(0.0, 1000.0);
    w.y = rng.uniform(0.0, 1000.0);
    w.z = rng.uniform(0.0, 100.0);
    if (node_tasks && rng.chance(0.5)) {
      w.task = TaskSpec{"", static_cast<double>(rng.between(0, 10)), rng.uniform(0.5, 10.0),
                        rng.uniform(0.0, 60.0)};
    }
    s.waypoints.push_back(w);
  }
  const double density = rng.uniform(0.3, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      // keep a path 1-2-...-n so that most missions have some route
      if (j != i + 1 && !rng.chance(density)) continue;
      EdgeSpec e;
      const bool flip = rng.chance(0.5);
      e.from = s.waypoints[static_cast<std::size_t>(flip ? j : i)].id;
      e.to = s.waypoints[static_cast<std::size_t>(flip ? i : j)].id;
      if (rng.chance(0.7)) {
        e.task = TaskSpec{"", static_cast<double>(rng.between(0, 10)), rng.uniform(0.5, 10.0),
                          rng.uniform(0.0, 300.0)};
      }
      s.edges.push_back(e);
    }
  }
  s.start = s.waypoints.front().id;
  s.destination = rng.chance(0.25) ? s.start : s.waypoints.back().id;
  s.allow_transit = rng.chance(0.3);
  // From hopeless to generous: a straight 1 km leg takes 333-2000 s.
  s.time_available = rng.uniform(100.0, 6000.0);
  return s;
}

/// A random walk from the start that never repeats a waypoint, closing the tour or
/// stopping at the destination when it gets there; valid or not, whatever it found.
inline Route random_walk(const Mission& m, std::uint64_t seed) {
  Rng rng(seed);
  Route r;
  std::vector<char> seen(m.size(), 0);
  NodeIndex at = m.start();
  r.nodes.push_back(at);
  seen[static_cast<std::size_t>(at)] = 1;
  for (std::size_t step = 0; step < m.size() + 1; ++step) {
    std::vector<NodeIndex> options;
    for (const NodeIndex j : m.neighbours(at)) {
      const bool back_home = m.closed_tour() && j == m.start() && r.nodes.size() > 2;
      if (!seen[static_cast<std::size_t>(j)] || back_home) options.push_back(j);
    }
    if (options.empty()) break;
    at = options[rng.below(options.size())];
    r.nodes.push_back(at);
    if (at == m.destination()) break;
    seen[static_cast<std::size_t>(at)] = 1;
  }
  if (m.allow_transit()) {
    for (std::size_t k = 0; k < r.legs(); ++k) r.transit.push_back(rng.chance(0.3) ? 1 : 0);
  }
  return r;
}

}  // namespace auvplan::testing
