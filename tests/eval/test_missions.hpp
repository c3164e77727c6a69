#pragma once
// Small missions for the evaluation tests, built in code so that every number is visible.

#include <optional>
#include <string>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::testing {

inline Mission good_mission(const std::string& name) {
  return read_mission_json(std::string(AUVPLAN_TEST_DATA) + "/good/" + name);
}

/// Route from waypoint ids.
inline Route ids(const Mission& m, std::initializer_list<const char*> names) {
  Route r;
  for (const char* n : names) r.nodes.push_back(m.find(n));
  return r;
}

// Five waypoints on a grid at depth 0, speed 1 m/s (times = metres):
//   s(0,0)  a(100,0)  b(200,0)  c(100,100)  d(200,100)
// edges: s-a 100 [t1: rho 4, xi 2, 10 s], a-b 100, b-c 141.42 [t2: rho 3, xi 1, 0 s],
//        c-a 100, a-d 141.42, s-d 223.61, b-d 100 [t3: rho 1, xi 4, 5 s]
inline MissionSpec grid_spec(double time_available = 1000.0, bool closed = false) {
  MissionSpec s;
  s.source = "grid";
  s.name = "grid";
  s.speed = 1.0;
  s.time_available = time_available;
  s.start = "s";
  s.destination = closed ? "s" : "d";
  auto wp = [](const char* id, double x, double y) {
    WaypointSpec w;
    w.id = id;
    w.x = x;
    w.y = y;
    return w;
  };
  s.waypoints = {wp("s", 0, 0), wp("a", 100, 0), wp("b", 200, 0), wp("c", 100, 100),
                 wp("d", 200, 100)};
  auto t = [](double rho, double xi, double delta) {
    TaskSpec task;
    task.priority = rho;
    task.risk = xi;
    task.duration = delta;
    return std::optional<TaskSpec>(task);
  };
  s.edges = {{"s", "a", t(4, 2, 10)},  {"a", "b", std::nullopt}, {"b", "c", t(3, 1, 0)},
             {"c", "a", std::nullopt}, {"a", "d", std::nullopt}, {"s", "d", std::nullopt},
             {"b", "d", t(1, 4, 5)}};
  return s;
}

}  // namespace auvplan::testing
