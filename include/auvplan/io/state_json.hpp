#pragma once
// The auvplan-state/1 document (docs/replanning.md) and the event objects of the service
// (docs/api.md), read strictly into the typed MissionState / MissionEvent (unknown keys are
// errors, every problem an InputError with its JSON path). Ids are checked against the
// mission later, by src/replan.

#include <nlohmann/json.hpp>
#include <string>

#include "auvplan/model/mission_state.hpp"

namespace auvplan {

inline constexpr const char* kStateFormat = "auvplan-state/1";

/// Parses an auvplan-state/1 document; InputError with the JSON path on any problem.
MissionState state_from_json(const nlohmann::json& doc, const std::string& source);
MissionState read_state_json(const std::string& path);
/// The state as an auvplan-state/1 document (round-trips through state_from_json).
nlohmann::json state_to_json(const MissionState& state);

/// Parses one event object. Types: "position" (at / edge), "task_done", "task_cancelled",
/// "task_added", "task_changed", "edge_closed", "edge_slower", "time" (time_available or
/// time_remaining), "destination"; every one may carry "elapsed".
MissionEvent event_from_json(const nlohmann::json& doc, const std::string& source);

/// Parses one task reference: "t7" (task id), {"edge": [a, b]} or {"waypoint": id}.
TaskRef task_ref_from_json(const nlohmann::json& v, const std::string& source,
                           const std::string& path);
/// Parses [a, b] or {"from": a, "to": b}.
EdgeRef edge_ref_from_json(const nlohmann::json& v, const std::string& source,
                           const std::string& path);
nlohmann::json task_ref_to_json(const TaskRef& r);
nlohmann::json edge_ref_to_json(const EdgeRef& r);

}  // namespace auvplan
