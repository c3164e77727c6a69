#pragma once
// Missions built in code for the re-planning tests: a hand-sized one whose times can be
// computed by hand, and random G2-like ones.

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan::testing {

/// Waypoints "0".."n-1" on a random square, every pair joined with probability `density`,
/// a task on each edge with probability `task_share`; start "0", destination "n-1".
inline MissionSpec random_spec(std::uint64_t seed, int n, double density, double task_share,
                               double time_available) {
  Rng rng(seed);
  MissionSpec s;
  s.source = "<test>";
  s.name = fmt::format("random-{}", seed);
  s.speed = 1.5;
  s.time_available = time_available;
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = std::to_string(i);
    w.numeric_id = true;
    w.x = rng.uniform(0.0, 3000.0);
    w.y = rng.uniform(0.0, 3000.0);
    s.waypoints.push_back(w);
  }
  int task = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!rng.chance(density) && !(j == i + 1)) continue;  // the chain keeps it connected
      EdgeSpec e{std::to_string(i), std::to_string(j), std::nullopt};
      if (rng.chance(task_share)) {
        e.task = TaskSpec{fmt::format("t{}", task++), static_cast<double>(rng.between(1, 10)),
                          static_cast<double>(rng.between(1, 100)), rng.uniform(0.0, 300.0)};
      }
      s.edges.push_back(e);
    }
  }
  s.start = "0";
  s.destination = std::to_string(n - 1);
  return s;
}

/// A square with a diagonal, 100 m sides, speed 1 m/s:
///   A(0,0) - B(100,0) - C(100,100) - D(0,100) - A, and A - C; start A, destination C.
/// Tasks: A-B "ab" (rho 4, xi 2, 10 s), B-C "bc" (rho 6, xi 3, 20 s), A-D "ad" (rho 1, xi 1,
/// 0 s), D-C none, A-C "ac" (rho 9, xi 9, 0 s).
inline MissionSpec square_spec() {
  MissionSpec s;
  s.source = "<square>";
  s.name = "square";
  s.speed = 1.0;
  s.time_available = 1000.0;
  auto wp = [](const char* id, double x, double y) {
    WaypointSpec w;
    w.id = id;
    w.x = x;
    w.y = y;
    return w;
  };
  s.waypoints = {wp("A", 0, 0), wp("B", 100, 0), wp("C", 100, 100), wp("D", 0, 100)};
  s.edges = {{"A", "B", TaskSpec{"ab", 4, 2, 10}},
             {"B", "C", TaskSpec{"bc", 6, 3, 20}},
             {"A", "D", TaskSpec{"ad", 1, 1, 0}},
             {"D", "C", std::nullopt},
             {"A", "C", TaskSpec{"ac", 9, 9, 0}}};
  s.start = "A";
  s.destination = "C";
  return s;
}

}  // namespace auvplan::testing
