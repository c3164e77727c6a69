#pragma once
// Paper-style missions for the micro-benchmarks: waypoints uniform in 10 km x 10 km x 100 m,
// a task (priority 1-10, risk 1-5, 60-600 s) on each edge, 3 m/s, 7 hours.

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <utility>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::bench {

/// `n` waypoints; each pair joined with probability `edge_chance`, and with `chain` every
/// consecutive pair too (so that a sparse graph still has routes). Start 1, destination n.
inline Mission paper_mission(int n, std::uint64_t seed, double edge_chance, bool chain) {
  Rng rng(seed);
  MissionSpec s;
  s.source = "bench";
  s.name = fmt::format("paper-like-{}", n);
  s.speed = 3.0;
  s.time_available = 25200.0;
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = fmt::format("{}", i + 1);
    w.x = rng.uniform(0.0, 10000.0);
    w.y = rng.uniform(0.0, 10000.0);
    w.z = rng.uniform(0.0, 100.0);
    s.waypoints.push_back(w);
  }
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!(chain && b == a + 1) && !rng.chance(edge_chance)) continue;
      TaskSpec t;
      t.id = fmt::format("t{}", ++k);
      t.priority = static_cast<double>(rng.between(1, 10));
      t.risk = static_cast<double>(rng.between(1, 5));
      t.duration = rng.uniform(60.0, 600.0);
      s.edges.push_back({fmt::format("{}", a + 1), fmt::format("{}", b + 1), t});
    }
  }
  s.start = std::string("1");
  s.destination = fmt::format("{}", n);
  return Mission(std::move(s));
}

}  // namespace auvplan::bench
