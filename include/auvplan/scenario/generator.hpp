#pragma once
// Seeded generator of paper-style missions (section VI): waypoints in a 10 km x 10 km x
// 100 m box, a target number of edges chosen at random while keeping the graph connected,
// and a task with priority, risk and duration on every edge (or every waypoint).
// Distributions, presets and the reasons for them: docs/scenarios.md.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

/// How waypoint positions are drawn.
enum class Topology {
  Uniform,   ///< uniform in the box (the paper's G1 and G2)
  Gaussian,  ///< normal around the box centre, redrawn until inside (Fig. 8's Monte Carlo)
};

/// Where the tasks are.
enum class TaskPlacement {
  Edges,      ///< one task per edge (the paper's model)
  Waypoints,  ///< one task per waypoint except start and destination; edges transit-only
};

/// Task parameter ranges; every draw is uniform and inclusive of both ends.
struct TaskDistribution {
  std::int64_t priority_min = 1;  ///< rho, integer
  std::int64_t priority_max = 10;
  double risk_min = 1.0;  ///< xi, percent, rounded to 0.01
  double risk_max = 5.0;
  std::int64_t duration_min = 60;  ///< delta, whole seconds
  std::int64_t duration_max = 300;
};

/// Everything the generator needs; the same ScenarioSpec gives a byte-identical mission.
struct ScenarioSpec {
  std::string name = "scenario";
  std::int64_t waypoints = 50;
  std::int64_t edges = -1;  ///< -1: the complete graph
  Topology topology = Topology::Uniform;
  double box_x = 10000.0;    ///< metres east
  double box_y = 10000.0;    ///< metres north
  double box_depth = 100.0;  ///< metres, z in [0, box_depth]
  /// Gaussian topology: standard deviation as a fraction of each side of the box.
  double gaussian_sigma = 0.25;
  double speed = 3.0;             ///< m/s
  double time_available = 25200;  ///< seconds (7 h, as in the paper)
  TaskDistribution tasks;
  TaskPlacement placement = TaskPlacement::Edges;
  bool allow_transit = false;
  bool closed_tour = false;  ///< destination = start (waypoint "1")
  std::uint64_t seed = 1;
};

/// Largest waypoint count the generator accepts (the mission's dense matrices grow as n^2).
inline constexpr std::int64_t kMaxScenarioWaypoints = 5000;

/// The presets "G1" (50 waypoints / 1197 edges), "G2" (100 / 4886) and "montecarlo"
/// (Fig. 8: 20 Gaussian waypoints, 30600 s); InputError for any other name.
ScenarioSpec scenario_preset(std::string_view name);
std::vector<std::string> scenario_preset_names();

/// Throws InputError (source "scenario", path = the option) when the spec cannot be
/// generated: too few or too many waypoints, an edge count outside [n-1, n(n-1)/2], empty
/// or reversed ranges, non-positive speed or time.
void check_scenario(const ScenarioSpec& spec);

/// The mission: waypoint ids "1".."n" (integers in JSON), start "1", destination "n" (or
/// "1" for a closed tour), edges listed by ascending (from, to). Checks the spec first.
MissionSpec generate_scenario(const ScenarioSpec& spec);

/// The mission `auvplan demo` runs: the G1 preset with a fixed built-in seed.
ScenarioSpec demo_scenario();

}  // namespace auvplan
