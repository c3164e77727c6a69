#include "auvplan/io/state_json.hpp"

#include <fmt/format.h>

#include <vector>

#include "auvplan/io/files.hpp"
#include "auvplan/io/json_reader.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/task_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {

using nlohmann::json;

namespace {

double probability_like(const JsonObject& o, const char* key, double lo, double hi) {
  const double v = o.number(key);
  if (v < lo || v > hi) o.fail(o.path(key), fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

double positive(const JsonObject& o, const char* key) {
  const double v = o.number(key);
  if (!(v > 0.0)) o.fail(o.path(key), fmt::format("must be > 0, got {}", v));
  return v;
}

const json& array_at(const JsonObject& o, const char* key) { return o.array(key); }

template <typename T, typename F>
std::vector<T> parse_list(const JsonObject& o, const char* key, F&& parse_one) {
  std::vector<T> out;
  if (!o.has(key)) return out;
  const json& a = array_at(o, key);
  for (std::size_t k = 0; k < a.size(); ++k) {
    out.push_back(parse_one(a[k], fmt::format("{}[{}]", o.path(key), k)));
  }
  return out;
}

}  // namespace

EdgeRef edge_ref_from_json(const json& v, const std::string& source, const std::string& path) {
  EdgeRef r;
  r.path = path;
  if (v.is_array()) {
    if (v.size() != 2) {
      throw InputError(source, path, fmt::format("an edge is [from, to], got {} items", v.size()));
    }
    r.from = json_id(v[0], source, path + "[0]");
    r.to = json_id(v[1], source, path + "[1]");
  } else {
    const JsonObject o(v, source, path);
    o.allow_only({"from", "to"});
    r.from = json_id(o.at("from"), source, o.path("from"));
    r.to = json_id(o.at("to"), source, o.path("to"));
  }
  if (r.from == r.to) throw InputError(source, path, "an edge joins two different waypoints");
  return r;
}

TaskRef task_ref_from_json(const json& v, const std::string& source, const std::string& path) {
  TaskRef r;
  r.path = path;
  if (v.is_string() || v.is_number_integer()) {
    r.kind = TaskRef::Kind::TaskId;
    r.id = json_id(v, source, path);
    return r;
  }
  const JsonObject o(v, source, path);
  o.allow_only({"task", "edge", "waypoint"});
  const int given = int(o.has("task")) + int(o.has("edge")) + int(o.has("waypoint"));
  if (given != 1) o.fail(path, "give exactly one of \"task\", \"edge\" or \"waypoint\"");
  if (o.has("task")) {
    r.kind = TaskRef::Kind::TaskId;
    r.id = json_id(o.at("task"), source, o.path("task"));
  } else if (o.has("edge")) {
    r.kind = TaskRef::Kind::Edge;
    const EdgeRef e = edge_ref_from_json(o.at("edge"), source, o.path("edge"));
    r.from = e.from;
    r.to = e.to;
  } else {
    r.kind = TaskRef::Kind::Waypoint;
    r.id = json_id(o.at("waypoint"), source, o.path("waypoint"));
  }
  return r;
}

json edge_ref_to_json(const EdgeRef& r) { return json::array({r.from, r.to}); }

json task_ref_to_json(const TaskRef& r) {
  switch (r.kind) {
    case TaskRef::Kind::TaskId:
      return json{{"task", r.id}};
    case TaskRef::Kind::Edge:
      return json{{"edge", json::array({r.from, r.to})}};
    case TaskRef::Kind::Waypoint:
      return json{{"waypoint", r.id}};
  }
  return json();
}

MissionState state_from_json(const json& doc, const std::string& source) {
  const JsonObject root(doc, source, "$");
  root.allow_only({"format", "elapsed", "visited", "position", "done", "cancelled", "added",
                   "changed", "closed", "slower", "time_available", "time_remaining",
                   "destination"});
  const std::string format = root.string("format");
  if (format != kStateFormat) {
    root.fail("$.format", fmt::format("expected \"{}\", got \"{}\"", kStateFormat, format));
  }
  MissionState s;
  s.source = source;
  s.elapsed = root.number_or("elapsed", 0.0);
  if (s.elapsed < 0.0) root.fail("$.elapsed", fmt::format("must be >= 0, got {}", s.elapsed));
  if (root.has("visited")) {
    const json& a = root.array("visited");
    for (std::size_t k = 0; k < a.size(); ++k) {
      s.visited.push_back(json_id(a[k], source, fmt::format("$.visited[{}]", k)));
    }
  }
  if (root.has("position")) {
    const JsonObject pos = root.object("position");
    pos.allow_only({"at", "edge"});
    if (pos.has("at") == pos.has("edge")) {
      pos.fail(pos.path(), "give exactly one of \"at\" (a waypoint) or \"edge\"");
    }
    if (pos.has("at")) {
      s.at = json_id(pos.at("at"), source, pos.path("at"));
    } else {
      const JsonObject e = pos.object("edge");
      e.allow_only({"from", "to", "fraction"});
      OnEdge oe;
      oe.path = e.path();
      oe.from = json_id(e.at("from"), source, e.path("from"));
      oe.to = json_id(e.at("to"), source, e.path("to"));
      if (oe.from == oe.to) e.fail(e.path(), "an edge joins two different waypoints");
      oe.fraction = e.has("fraction") ? probability_like(e, "fraction", 0.0, 1.0) : 0.0;
      s.on_edge = oe;
    }
  }
  auto task_ref = [&](const json& v, const std::string& p) {
    return task_ref_from_json(v, source, p);
  };
  auto edge_ref = [&](const json& v, const std::string& p) {
    return edge_ref_from_json(v, source, p);
  };
  s.done = parse_list<TaskRef>(root, "done", task_ref);
  s.cancelled = parse_list<TaskRef>(root, "cancelled", task_ref);
  s.closed = parse_list<EdgeRef>(root, "closed", edge_ref);
  s.added = parse_list<AddedTask>(root, "added", [&](const json& v, const std::string& p) {
    const JsonObject o(v, source, p);
    o.allow_only({"edge", "task"});
    AddedTask a;
    a.edge = edge_ref_from_json(o.at("edge"), source, o.path("edge"));
    a.task = task_from_json(o.object("task"));
    a.path = o.path("task");
    return a;
  });
  s.changed = parse_list<TaskChange>(root, "changed", [&](const json& v, const std::string& p) {
    const JsonObject o(v, source, p);
    o.allow_only({"task", "edge", "waypoint", "priority", "risk", "duration"});
    json ref = json::object();
    for (const char* k : {"task", "edge", "waypoint"}) {
      if (o.has(k)) ref[k] = o.at(k);
    }
    TaskChange c;
    c.path = p;
    c.task = task_ref_from_json(ref, source, p);
    c.priority = o.optional_number("priority");
    c.risk = o.optional_number("risk");
    c.duration = o.optional_number("duration");
    if (!c.priority && !c.risk && !c.duration) {
      o.fail(p, "give at least one of \"priority\", \"risk\", \"duration\"");
    }
    return c;
  });
  s.slower = parse_list<SlowEdge>(root, "slower", [&](const json& v, const std::string& p) {
    const JsonObject o(v, source, p);
    o.allow_only({"edge", "factor"});
    SlowEdge e;
    e.edge = edge_ref_from_json(o.at("edge"), source, o.path("edge"));
    e.factor = positive(o, "factor");
    return e;
  });
  if (root.has("time_available") && root.has("time_remaining")) {
    root.fail("$.time_remaining", "give either time_available or time_remaining, not both");
  }
  if (root.has("time_available")) s.time_available = positive(root, "time_available");
  if (root.has("time_remaining")) {
    s.time_remaining = root.number("time_remaining");
    if (*s.time_remaining < 0.0) root.fail("$.time_remaining", "must be >= 0");
    budget_from_remaining(s.elapsed, *s.time_remaining, source, "$.time_remaining");
  }
  if (root.has("destination"))
    s.destination = json_id(root.at("destination"), source, "$.destination");
  return s;
}

MissionState read_state_json(const std::string& path) {
  return state_from_json(parse_json_text(read_text_file(path), path), path);
}

json state_to_json(const MissionState& s) {
  json doc;
  doc["format"] = kStateFormat;
  doc["elapsed"] = s.elapsed;
  if (!s.visited.empty()) doc["visited"] = s.visited;
  if (s.at) doc["position"] = {{"at", *s.at}};
  if (s.on_edge) {
    doc["position"] = {
        {"edge",
         {{"from", s.on_edge->from}, {"to", s.on_edge->to}, {"fraction", s.on_edge->fraction}}}};
  }
  auto refs = [](const std::vector<TaskRef>& v) {
    json a = json::array();
    for (const auto& r : v) a.push_back(task_ref_to_json(r));
    return a;
  };
  if (!s.done.empty()) doc["done"] = refs(s.done);
  if (!s.cancelled.empty()) doc["cancelled"] = refs(s.cancelled);
  if (!s.added.empty()) {
    json a = json::array();
    for (const auto& t : s.added) {
      a.push_back({{"edge", edge_ref_to_json(t.edge)}, {"task", task_to_json(t.task)}});
    }
    doc["added"] = a;
  }
  if (!s.changed.empty()) {
    json a = json::array();
    for (const auto& c : s.changed) {
      json j = task_ref_to_json(c.task);
      if (c.priority) j["priority"] = *c.priority;
      if (c.risk) j["risk"] = *c.risk;
      if (c.duration) j["duration"] = *c.duration;
      a.push_back(j);
    }
    doc["changed"] = a;
  }
  if (!s.closed.empty()) {
    json a = json::array();
    for (const auto& e : s.closed) a.push_back(edge_ref_to_json(e));
    doc["closed"] = a;
  }
  if (!s.slower.empty()) {
    json a = json::array();
    for (const auto& e : s.slower)
      a.push_back({{"edge", edge_ref_to_json(e.edge)}, {"factor", e.factor}});
    doc["slower"] = a;
  }
  if (s.time_available) doc["time_available"] = *s.time_available;
  if (s.time_remaining) doc["time_remaining"] = *s.time_remaining;
  if (s.destination) doc["destination"] = *s.destination;
  return doc;
}

}  // namespace auvplan
