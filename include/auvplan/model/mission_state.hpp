#pragma once
// The state of a mission underway (auvplan-state/1) and the events that change it
// (docs/replanning.md, docs/api.md), typed: src/io reads and writes them, src/replan
// resolves them against a mission. Ids are not checked here; JSON paths are kept so that
// the checks against the mission name the field of the document.

#include <optional>
#include <string>
#include <vector>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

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

/// One event, as read: the fields of its type are set, the others left empty. Event paths
/// are fixed by the format ("$.at", "$.edge", "$.task", "$.destination").
struct MissionEvent {
  enum class Type {
    Position,
    TaskDone,
    TaskCancelled,
    TaskAdded,
    TaskChanged,
    EdgeClosed,
    EdgeSlower,
    Time,
    Destination
  };
  Type type = Type::Position;
  std::optional<double> elapsed;           ///< every type: seconds since the start
  std::optional<std::string> at;           ///< Position: at a waypoint
  std::optional<OnEdge> on_edge;           ///< Position: on an edge
  std::optional<TaskRef> task;             ///< TaskDone, TaskCancelled
  std::optional<AddedTask> added;          ///< TaskAdded
  std::optional<TaskChange> changed;       ///< TaskChanged
  std::optional<EdgeRef> edge;             ///< EdgeClosed
  std::optional<SlowEdge> slower;          ///< EdgeSlower
  std::optional<double> time_available;    ///< Time
  std::optional<double> time_remaining;    ///< Time
  std::optional<std::string> destination;  ///< Destination
};

/// The total budget (seconds since the start) that `remaining` seconds left at `elapsed`
/// make: elapsed + remaining, at least 1e-9 s. InputError (source, path) when the sum is not
/// finite: the mission would refuse it naming its own file.
double budget_from_remaining(double elapsed, double remaining, const std::string& source,
                             const std::string& path);

}  // namespace auvplan
