#pragma once
// Events that change a mission underway (docs/api.md): each updates a MissionState the way
// the vehicle or the shore station reports it. Read by src/io (event_from_json).

#include <string>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/mission_state.hpp"

namespace auvplan {

/// Applies one event to `state`: its "elapsed" (seconds since the start) never decreases,
/// the waypoints it names (position, destination) are the mission's, the edges it closes,
/// slows or gives a task are not closed yet; InputError (source, the event's JSON path)
/// otherwise. Task and edge ids are checked when the state is resolved (resolve_state).
void apply_event(MissionState& state, const MissionEvent& event, const Mission& mission,
                 const std::string& source);

/// The edge events recorded in `state` in the order they happen: apply_event and the
/// simulator's scripted events (`auvplan simulate --event`) both go through these, so the
/// order rule lives here. An edge closed by an earlier event is gone: closing it again,
/// slowing it or adding a task on it is refused (InputError: `source`, the edge's path).
/// Whether the edge is one of the mission as the earlier events left it (an edge added by
/// an earlier task_added counts) is checked by resolve_state on the state so far.
void record_edge_closed(MissionState& state, EdgeRef edge, const std::string& source);
void record_edge_slower(MissionState& state, SlowEdge slower, const std::string& source);
void record_task_added(MissionState& state, AddedTask added, const std::string& source);

}  // namespace auvplan
