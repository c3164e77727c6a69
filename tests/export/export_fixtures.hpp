#pragma once
// A small geographic mission and a route on it, shared by the export and plot tests.

#include <nlohmann/json.hpp>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::test {

/// Four waypoints around (43.0 N, 70.0 W) in lat/lon at 0..40 m depth, a square of edges
/// with tasks, a uniform current and a no-go zone outside the square.
inline nlohmann::json geo_mission_json() {
  return nlohmann::json::parse(R"({
    "format": "auvplan-mission/1", "name": "casco \"bay\" & co",
    "vehicle": {"speed": 1.5}, "time_available": 20000,
    "origin": {"lat": 43.0, "lon": -70.0},
    "start": 0, "destination": 0,
    "waypoints": [
      {"id": 0, "lat": 43.0, "lon": -70.0, "depth": 0},
      {"id": 1, "lat": 43.01, "lon": -70.0, "depth": 20, "task": {"id": "drop", "priority": 1, "risk": 1, "duration": 60}},
      {"id": 2, "lat": 43.01, "lon": -69.985, "depth": 40},
      {"id": 3, "lat": 43.0, "lon": -69.985, "depth": 10}],
    "edges": [
      {"from": 0, "to": 1, "task": {"id": "survey, north", "priority": 4, "risk": 2, "duration": 100}},
      {"from": 1, "to": 2, "task": {"priority": 1, "risk": 1}},
      {"from": 2, "to": 3},
      {"from": 3, "to": 0, "task": {"id": "t30", "priority": 3, "risk": 1}}],
    "currents": {"type": "uniform", "east": 0.2, "north": 0.1},
    "no_go_zones": [{"name": "wreck", "polygon": [
      {"lat": 43.02, "lon": -70.01}, {"lat": 43.03, "lon": -70.01}, {"lat": 43.03, "lon": -70.0}]}]
  })");
}

inline Mission make_mission(const nlohmann::json& doc) {
  MissionSpec spec = mission_spec_from_json(doc, "geo.json");
  prepare_environment(spec);
  return Mission(std::move(spec));
}

/// The tour 0 -> 1 -> 2 -> 3 -> 0.
inline Route square_route() { return Route{{0, 1, 2, 3, 0}, {}}; }

}  // namespace auvplan::test
