// The event objects of the service (docs/api.md). The checks that need the mission or the
// state (ids, time going forward, edges closed before) are src/replan's apply_event.

#include <fmt/format.h>

#include <initializer_list>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/io/task_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {

using nlohmann::json;

namespace {

using Type = MissionEvent::Type;

void position(const JsonObject& o, MissionEvent& e) {
  o.allow_only({"type", "elapsed", "at", "edge"});
  if (o.has("at") == o.has("edge"))
    o.fail("$", "give exactly one of \"at\" (a waypoint) or \"edge\"");
  e.elapsed = o.optional_number("elapsed");
  if (o.has("at")) {
    e.at = json_id(o.at("at"), o.source(), "$.at");
    return;
  }
  const JsonObject eo = o.object("edge");
  eo.allow_only({"from", "to", "fraction"});
  OnEdge oe;
  oe.path = "$.edge";
  oe.from = json_id(eo.at("from"), o.source(), "$.edge.from");
  oe.to = json_id(eo.at("to"), o.source(), "$.edge.to");
  oe.fraction = eo.number_or("fraction", 0.0);
  if (oe.fraction < 0.0 || oe.fraction > 1.0)
    eo.fail("$.edge.fraction", fmt::format("must be in [0, 1], got {}", oe.fraction));
  if (oe.from == oe.to) eo.fail("$.edge", "an edge joins two different waypoints");
  e.on_edge = std::move(oe);
}

void task_changed(const JsonObject& o, MissionEvent& e) {
  o.allow_only({"type", "elapsed", "task", "priority", "risk", "duration"});
  e.elapsed = o.optional_number("elapsed");
  TaskChange c;
  c.path = "$";  // the new values sit beside "task"
  c.task = task_ref_from_json(o.at("task"), o.source(), "$.task");
  c.priority = o.optional_number("priority");
  c.risk = o.optional_number("risk");
  c.duration = o.optional_number("duration");
  if (!c.priority && !c.risk && !c.duration)
    o.fail("$", "give at least one of \"priority\", \"risk\", \"duration\"");
  e.changed = std::move(c);
}

void time(const JsonObject& o, MissionEvent& e) {
  o.allow_only({"type", "elapsed", "time_available", "time_remaining"});
  if (o.has("time_available") && o.has("time_remaining")) {
    o.fail("$.time_remaining", "give either time_available or time_remaining, not both");
  }
  e.elapsed = o.optional_number("elapsed");
  e.time_available = o.optional_number("time_available");
  if (e.time_available && !(*e.time_available > 0.0))
    o.fail("$.time_available", fmt::format("must be > 0, got {}", *e.time_available));
  e.time_remaining = o.optional_number("time_remaining");
  if (e.time_remaining && *e.time_remaining < 0.0)
    o.fail("$.time_remaining", fmt::format("must be >= 0, got {}", *e.time_remaining));
}

}  // namespace

MissionEvent event_from_json(const json& doc, const std::string& source) {
  const JsonObject o(doc, source, "$");
  const std::string type = o.string("type");
  MissionEvent e;
  // The keys every other type shares; "position" and "time" check more before "elapsed".
  auto begin = [&](Type t, std::initializer_list<const char*> keys) {
    e.type = t;
    o.allow_only(keys);
    e.elapsed = o.optional_number("elapsed");
  };
  if (type == "position") {
    e.type = Type::Position;
    position(o, e);
  } else if (type == "task_done" || type == "task_cancelled") {
    begin(type == "task_done" ? Type::TaskDone : Type::TaskCancelled, {"type", "elapsed", "task"});
    e.task = task_ref_from_json(o.at("task"), source, "$.task");
  } else if (type == "task_added") {
    begin(Type::TaskAdded, {"type", "elapsed", "edge", "task"});
    e.added = AddedTask{edge_ref_from_json(o.at("edge"), source, "$.edge"),
                        task_from_json(o.object("task")), "$.task"};
  } else if (type == "task_changed") {
    e.type = Type::TaskChanged;
    task_changed(o, e);
  } else if (type == "edge_closed") {
    begin(Type::EdgeClosed, {"type", "elapsed", "edge"});
    e.edge = edge_ref_from_json(o.at("edge"), source, "$.edge");
  } else if (type == "edge_slower") {
    begin(Type::EdgeSlower, {"type", "elapsed", "edge", "factor"});
    SlowEdge s{edge_ref_from_json(o.at("edge"), source, "$.edge"), o.number("factor")};
    if (!(s.factor > 0.0)) o.fail("$.factor", fmt::format("must be > 0, got {}", s.factor));
    e.slower = std::move(s);
  } else if (type == "time") {
    e.type = Type::Time;
    time(o, e);
  } else if (type == "destination") {
    begin(Type::Destination, {"type", "elapsed", "destination"});
    e.destination = json_id(o.at("destination"), source, "$.destination");
  } else {
    o.fail("$.type", "unknown event type \"" + type +
                         "\"; expected one of: position, task_done, task_cancelled, task_added, "
                         "task_changed, edge_closed, edge_slower, time, destination");
  }
  return e;
}

}  // namespace auvplan
