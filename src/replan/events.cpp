#include "auvplan/replan/events.hpp"

#include <fmt/format.h>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {

using nlohmann::json;

namespace {

bool same_edge(const EdgeRef& a, const EdgeRef& b) {
  return (a.from == b.from && a.to == b.to) || (a.from == b.to && a.to == b.from);
}

void check_not_closed(const MissionState& s, const EdgeRef& e, const std::string& source,
                      const char* what) {
  for (const EdgeRef& c : s.closed) {
    if (same_edge(c, e)) {
      throw InputError(
          source, e.path,
          fmt::format("edge \"{}\"-\"{}\" was closed by an earlier event; it cannot be {}", e.from,
                      e.to, what));
    }
  }
}

}  // namespace

void record_edge_closed(MissionState& s, EdgeRef edge, const std::string& source) {
  check_not_closed(s, edge, source, "closed again");
  s.closed.push_back(std::move(edge));
}

void record_edge_slower(MissionState& s, SlowEdge slower, const std::string& source) {
  check_not_closed(s, slower.edge, source, "slowed");
  s.slower.push_back(std::move(slower));
}

void record_task_added(MissionState& s, AddedTask added, const std::string& source) {
  check_not_closed(s, added.edge, source, "given a task");
  s.added.push_back(std::move(added));
}

void apply_event(MissionState& s, const json& event, const Mission& mission,
                 const std::string& source) {
  const JsonObject o(event, source, "$");
  const std::string type = o.string("type");
  auto set_elapsed = [&]() {
    if (!o.has("elapsed")) return;
    const double t = o.number("elapsed");
    if (t < s.elapsed) {
      o.fail("$.elapsed",
             fmt::format("time goes forward: {} s is before the last report ({} s)", t, s.elapsed));
    }
    s.elapsed = t;
  };
  auto waypoint = [&](const json& v, const std::string& path) {
    std::string id = json_id(v, source, path);
    if (mission.find(id) < 0) {
      o.fail(path, fmt::format("unknown waypoint \"{}\" in mission \"{}\"", id, mission.name()));
    }
    return id;
  };
  if (s.visited.empty()) s.visited.push_back(mission.spec().start);
  s.last_visited_path.clear();  // a path names a field of this event only
  if (type == "position") {
    o.allow_only({"type", "elapsed", "at", "edge"});
    if (o.has("at") == o.has("edge"))
      o.fail("$", "give exactly one of \"at\" (a waypoint) or \"edge\"");
    set_elapsed();
    if (o.has("at")) {
      const std::string at = waypoint(o.at("at"), "$.at");
      if (s.on_edge && s.on_edge->to != at && s.on_edge->from != at) {
        o.fail("$.at", fmt::format("the vehicle is on edge \"{}\"-\"{}\", it cannot be at \"{}\"",
                                   s.on_edge->from, s.on_edge->to, at));
      }
      if (at != s.visited.back()) {
        s.visited.push_back(at);
        s.last_visited_path = "$.at";
      }
      s.at = at;
      s.on_edge.reset();
    } else {
      const JsonObject e = o.object("edge");
      e.allow_only({"from", "to", "fraction"});
      OnEdge oe;
      oe.path = "$.edge";
      oe.from = waypoint(e.at("from"), "$.edge.from");
      oe.to = waypoint(e.at("to"), "$.edge.to");
      oe.fraction = e.number_or("fraction", 0.0);
      if (oe.fraction < 0.0 || oe.fraction > 1.0)
        e.fail("$.edge.fraction", fmt::format("must be in [0, 1], got {}", oe.fraction));
      if (oe.from == oe.to) e.fail("$.edge", "an edge joins two different waypoints");
      if (oe.from != s.visited.back()) {
        s.visited.push_back(oe.from);
        s.last_visited_path = "$.edge.from";
      }
      s.at.reset();
      s.on_edge = oe;
    }
  } else if (type == "task_done" || type == "task_cancelled") {
    o.allow_only({"type", "elapsed", "task"});
    set_elapsed();
    TaskRef r = task_ref_from_json(o.at("task"), source, "$.task");
    (type == "task_done" ? s.done : s.cancelled).push_back(std::move(r));
  } else if (type == "task_added") {
    o.allow_only({"type", "elapsed", "edge", "task"});
    set_elapsed();
    AddedTask a;
    a.edge = edge_ref_from_json(o.at("edge"), source, "$.edge");
    a.path = "$.task";
    const JsonObject t = o.object("task");
    t.allow_only({"id", "priority", "risk", "duration"});
    if (t.has("id")) a.task.id = json_id(t.at("id"), source, "$.task.id");
    a.task.priority = t.number("priority");
    a.task.risk = t.number("risk");
    a.task.duration = t.number_or("duration", 0.0);
    record_task_added(s, std::move(a), source);
  } else if (type == "task_changed") {
    o.allow_only({"type", "elapsed", "task", "priority", "risk", "duration"});
    set_elapsed();
    TaskChange c;
    c.path = "$";  // the new values sit beside "task"
    c.task = task_ref_from_json(o.at("task"), source, "$.task");
    c.priority = o.optional_number("priority");
    c.risk = o.optional_number("risk");
    c.duration = o.optional_number("duration");
    if (!c.priority && !c.risk && !c.duration)
      o.fail("$", "give at least one of \"priority\", \"risk\", \"duration\"");
    s.changed.push_back(std::move(c));
  } else if (type == "edge_closed") {
    o.allow_only({"type", "elapsed", "edge"});
    set_elapsed();
    record_edge_closed(s, edge_ref_from_json(o.at("edge"), source, "$.edge"), source);
  } else if (type == "edge_slower") {
    o.allow_only({"type", "elapsed", "edge", "factor"});
    set_elapsed();
    SlowEdge e;
    e.edge = edge_ref_from_json(o.at("edge"), source, "$.edge");
    e.factor = o.number("factor");
    if (!(e.factor > 0.0)) o.fail("$.factor", fmt::format("must be > 0, got {}", e.factor));
    record_edge_slower(s, std::move(e), source);
  } else if (type == "time") {
    o.allow_only({"type", "elapsed", "time_available", "time_remaining"});
    if (o.has("time_available") && o.has("time_remaining")) {
      o.fail("$.time_remaining", "give either time_available or time_remaining, not both");
    }
    set_elapsed();
    if (o.has("time_available")) {
      const double t = o.number("time_available");
      if (!(t > 0.0)) o.fail("$.time_available", fmt::format("must be > 0, got {}", t));
      s.time_available = t;
      s.time_remaining.reset();
    }
    if (o.has("time_remaining")) {
      const double t = o.number("time_remaining");
      if (t < 0.0) o.fail("$.time_remaining", fmt::format("must be >= 0, got {}", t));
      // Kept as a total budget so that later position reports count down from it.
      s.time_available = budget_from_remaining(s.elapsed, t, source, "$.time_remaining");
      s.time_remaining.reset();
    }
  } else if (type == "destination") {
    o.allow_only({"type", "elapsed", "destination"});
    set_elapsed();
    s.destination = waypoint(o.at("destination"), "$.destination");
  } else {
    o.fail("$.type", "unknown event type \"" + type +
                         "\"; expected one of: position, task_done, task_cancelled, task_added, "
                         "task_changed, edge_closed, edge_slower, time, destination");
  }
}

}  // namespace auvplan
