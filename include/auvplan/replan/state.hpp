#pragma once
// The state of a mission underway (auvplan-state/1, docs/replanning.md): where the vehicle
// is, what it has done, and what changed since the plan was made. Parsed strictly (unknown
// keys are errors); ids are checked against the mission when the state is resolved.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

inline constexpr const char* kStateFormat = "auvplan-state/1";

/// A task named by its task id, by the edge it lies on, or by the waypoint that holds it.
struct TaskRef {
  enum class Kind { TaskId, Edge, Waypoint };
  Kind kind = Kind::TaskId;
  std::string id;    ///< task id (TaskId) or waypoint id (Waypoint)
  std::string from;  ///< Edge: one end
  std::string to;    ///< Edge: the other end
  std::string path;  ///< JSON path, for error messages
};

/// An undirected edge {from, to}.
struct EdgeRef {
  std::string from;
  std::string to;
  std::string path;
};

struct TaskChange {
  TaskRef task;
  std::optional<double> priority;
  std::optional<double> risk;
  std::optional<double> duration;
  std::string path;  ///< JSON path of the object holding the new values, for error messages
};

/// A new task on an existing task-free edge, or on a new edge between existing waypoints.
struct AddedTask {
  EdgeRef edge;
  TaskSpec task;
  std::string path;  ///< JSON path of the task object, for error messages
};

struct SlowEdge {
  EdgeRef edge;
  double factor = 1.0;  ///< transit time multiplier, > 0 (> 1 slower)
};

/// On an edge: the vehicle finishes it (and its task) before anything else.
struct OnEdge {
  std::string from;
  std::string to;
  double fraction = 0.0;  ///< of the leg time already done, [0, 1]
  std::string path;
};

struct MissionState {
  std::string source = "<state>";  ///< names the state in error messages
  double elapsed = 0.0;            ///< seconds since the mission started
  /// Waypoints reached so far, in order, the mission start first; the last one is the
  /// current waypoint (or the edge's `from` when on an edge). Empty: take the executed
  /// part from the previous route.
  std::vector<std::string> visited;
  /// The JSON path that names the last `visited` entry in error messages instead of
  /// "$.visited[k]" (empty: that one). apply_event sets it to the field of the position
  /// report that appended the entry ("$.at", "$.edge.from"). Not part of the document.
  std::string last_visited_path;
  std::optional<std::string> at;  ///< current waypoint (exclusive with on_edge)
  std::optional<OnEdge> on_edge;
  std::vector<TaskRef> done;
  std::vector<TaskRef> cancelled;
  std::vector<AddedTask> added;
  std::vector<TaskChange> changed;
  std::vector<EdgeRef> closed;
  std::vector<SlowEdge> slower;
  std::optional<double> time_available;  ///< new total budget since mission start, seconds
  std::optional<double> time_remaining;  ///< or: seconds left from now (battery estimate)
  std::optional<std::string> destination;
};

/// The total budget (seconds since the start) that `remaining` seconds left at `elapsed`
/// make: elapsed + remaining, at least 1e-9 s. InputError (source, path) when the sum is not
/// finite: the mission would refuse it naming its own file.
double budget_from_remaining(double elapsed, double remaining, const std::string& source,
                             const std::string& path);

/// Parses an auvplan-state/1 document; InputError with the JSON path on any problem.
MissionState state_from_json(const nlohmann::json& doc, const std::string& source);
MissionState read_state_json(const std::string& path);
/// The state as an auvplan-state/1 document (round-trips through state_from_json).
nlohmann::json state_to_json(const MissionState& state);

/// Parses one task reference: "t7" (task id), {"edge": [a, b]} or {"waypoint": id}.
TaskRef task_ref_from_json(const nlohmann::json& v, const std::string& source,
                           const std::string& path);
/// Parses [a, b] or {"from": a, "to": b}.
EdgeRef edge_ref_from_json(const nlohmann::json& v, const std::string& source,
                           const std::string& path);
nlohmann::json task_ref_to_json(const TaskRef& r);
nlohmann::json edge_ref_to_json(const EdgeRef& r);

}  // namespace auvplan
