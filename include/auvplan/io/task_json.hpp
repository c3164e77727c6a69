#pragma once
// The task object of every document that holds one (auvplan-mission/1 waypoints and edges,
// auvplan-state/1 "added", the "task_added" event): one reader, one writer.

#include <nlohmann/json.hpp>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

/// {"id"?, "priority", "risk", "duration"?, "name"?}: types and keys checked (InputError at
/// the key's path); the values' bounds are task_problem's, checked where the task is used.
/// "name" is informative (a string) and not kept.
TaskSpec task_from_json(const JsonObject& o);

/// The task as its document object (no "id" when the id is empty).
nlohmann::json task_to_json(const TaskSpec& t);

}  // namespace auvplan
