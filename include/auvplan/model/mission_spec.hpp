#pragma once
// The raw, unvalidated description of a mission, as read from a file or built by a
// generator. A Mission is made from it once, validated in its constructor.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auvplan/model/environment_spec.hpp"

namespace auvplan {

/// Limits a Mission is validated against; readers check the waypoint count before they
/// allocate for it. The dense matrices cost kMatrixBytesPerPair bytes per ordered pair
/// (three doubles and an int32): 112 MB at 2000 waypoints, 700 MB at this limit.
inline constexpr std::size_t kMaxWaypoints = 5000;
inline constexpr double kMatrixBytesPerPair = 3 * sizeof(double) + sizeof(std::int32_t);
/// A task's weight (priority / risk, or a score) at most: weights enter the exact planner's
/// LP, whose solver refuses coefficients of 1e25 and more.
inline constexpr double kMaxTaskWeight = 1e12;

/// A task: what the vehicle does on an edge (the paper's model) or at a waypoint.
struct TaskSpec {
  std::string id;         ///< unique among all tasks of the mission; may be empty
  double priority = 0.0;  ///< rho >= 0
  double risk = 1.0;      ///< xi, a percentage in (0, 100]
  double duration = 0.0;  ///< delta >= 0, seconds, on top of the travel time
};

/// A task value out of its bounds: where it sits under the task (".priority", ".risk" or
/// ".duration", a JSON path suffix) and the problem.
struct TaskProblem {
  std::string_view path;
  std::string problem;
};

/// The first value of `t` out of its bounds (each finite; priority >= 0, risk a percentage in
/// (0, 100], priority / risk <= kMaxTaskWeight, duration >= 0), or nothing. The one check of
/// a task's values: missions, re-planning states and events, simulated events.
std::optional<TaskProblem> task_problem(const TaskSpec& t);

/// A geodetic position (WGS-84), for missions given in latitude/longitude.
struct GeoPoint {
  double lat = 0.0;    ///< degrees north
  double lon = 0.0;    ///< degrees east
  double depth = 0.0;  ///< metres, positive down
};

struct WaypointSpec {
  std::string id;                ///< unique; integers in the file are kept as their decimal text
  bool numeric_id = false;       ///< the file gave the id as an integer (written back as one)
  double x = 0.0;                ///< metres east
  double y = 0.0;                ///< metres north
  double z = 0.0;                ///< metres depth, positive down
  std::optional<TaskSpec> task;  ///< a task done on visiting the waypoint (node profit)
  /// Given as lat/lon/depth: x, y, z are filled in from it by the environment step
  /// (src/env) in the local east-north-down frame of MissionSpec::origin.
  std::optional<GeoPoint> geo;
};

struct EdgeSpec {
  std::string from;
  std::string to;
  std::optional<TaskSpec> task;  ///< absent: a transit-only edge
};

struct MissionSpec {
  std::string source;  ///< file name (or "<embedded>") used in error messages
  std::string name;
  double speed = 0.0;           ///< vehicle speed through the water, m/s, > 0
  double time_available = 0.0;  ///< seconds, > 0
  std::string start;
  std::string destination;
  std::vector<WaypointSpec> waypoints;
  std::vector<EdgeSpec> edges;  ///< undirected, at most one per pair, no self-loops
  bool allow_transit = false;   ///< an edge may be travelled without doing its task
  std::string description;

  /// Places the local frame on the globe (required for lat/lon waypoints and for
  /// geographic exports); depth is ignored.
  std::optional<GeoPoint> origin;

  /// The environment sections as read (currents, no-go zones, bathymetry, energy), for the
  /// environment step (src/env) to apply before the Mission is built.
  EnvironmentSpec environment;

  /// Non-geometric instances (TSPLIB EXPLICIT, ATT, GEO...): a symmetric n*n row-major
  /// distance matrix in waypoint order that replaces the 3-D Euclidean distance.
  std::optional<std::vector<double>> distance_matrix;

  /// Environment effects (currents): a directed n*n row-major matrix of transit times in
  /// seconds that replaces distance / speed; +infinity marks a leg the vehicle cannot make.
  std::optional<std::vector<double>> transit_time_matrix;

  /// Where the JSON paths in error messages point for waypoints/edges ("$.waypoints").
  /// Readers of other formats set their own (e.g. "NODE_COORD_SECTION").
  std::string waypoints_path = "$.waypoints";
  std::string edges_path = "$.edges";
};

}  // namespace auvplan
