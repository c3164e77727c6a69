#include "auvplan/io/mission_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <unordered_set>
#include <vector>

#include "auvplan/io/files.hpp"
#include "auvplan/io/json_reader.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

constexpr const char* kEnvironmentKeys[] = {"currents", "no_go_zones", "bathymetry", "energy"};

TaskSpec parse_task(const JsonObject& o) {
  o.allow_only({"id", "priority", "risk", "duration", "name"});
  TaskSpec t;
  if (o.has("id")) t.id = json_id(o.at("id"), o.source(), o.path("id"));
  t.priority = o.number("priority");
  t.risk = o.number("risk");
  t.duration = o.number_or("duration", 0.0);
  return t;
}

WaypointSpec parse_waypoint(const JsonObject& o) {
  o.allow_only({"id", "x", "y", "z", "lat", "lon", "depth", "task", "name"});
  WaypointSpec w;
  w.id = json_id(o.at("id"), o.source(), o.path("id"), &w.numeric_id);
  const bool local = o.has("x") || o.has("y") || o.has("z");
  const bool geo = o.has("lat") || o.has("lon");
  if (local && geo) o.fail(o.path(), "give either x/y/z or lat/lon/depth, not both");
  if (geo) {
    GeoPoint g;
    g.lat = o.number("lat");
    g.lon = o.number("lon");
    g.depth = o.number_or("depth", 0.0);
    if (g.lat < -90.0 || g.lat > 90.0)
      o.fail(o.path("lat"), fmt::format("must be in [-90, 90], got {}", g.lat));
    if (g.lon < -180.0 || g.lon > 360.0)
      o.fail(o.path("lon"), fmt::format("must be in [-180, 360], got {}", g.lon));
    w.geo = g;
    w.z = g.depth;
  } else {
    if (o.has("depth")) o.fail(o.path("depth"), "depth goes with lat/lon; use z with x/y");
    w.x = o.number("x");
    w.y = o.number("y");
    w.z = o.number_or("z", 0.0);
  }
  if (o.has("task")) w.task = parse_task(o.object("task"));
  return w;
}

EdgeSpec parse_edge(const JsonObject& o) {
  o.allow_only({"from", "to", "task"});
  EdgeSpec e;
  e.from = json_id(o.at("from"), o.source(), o.path("from"));
  e.to = json_id(o.at("to"), o.source(), o.path("to"));
  if (o.has("task")) {
    if (o.at("task").is_null()) return e;
    e.task = parse_task(o.object("task"));
  }
  return e;
}

GeoPoint parse_origin(const JsonObject& o) {
  o.allow_only({"lat", "lon"});
  GeoPoint g;
  g.lat = o.number("lat");
  g.lon = o.number("lon");
  if (g.lat < -90.0 || g.lat > 90.0)
    o.fail(o.path("lat"), fmt::format("must be in [-90, 90], got {}", g.lat));
  if (g.lon < -180.0 || g.lon > 360.0)
    o.fail(o.path("lon"), fmt::format("must be in [-180, 360], got {}", g.lon));
  return g;
}

// What nlohmann's parser lets through but a strict reader must not: a repeated key in an
// object (the last would silently win, hiding a typo or a merge accident) and nesting so
// deep that recursive code (dump, copies) could overflow the stack. A SAX handler that
// checks both, tracks the JSON path for error messages, and builds the document with
// nlohmann's own DOM builder. (nlohmann's parser-callback API would be simpler but scans
// the parent array after every object, quadratic in the number of edges.)
class StrictSax {
 public:
  static constexpr std::size_t kMaxDepth = 256;
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  StrictSax(json& result, std::string source) : dom_(result, true), source_(std::move(source)) {}

  bool null() { return value(dom_.null()); }
  bool boolean(bool v) { return value(dom_.boolean(v)); }
  bool number_integer(number_integer_t v) { return value(dom_.number_integer(v)); }
  bool number_unsigned(number_unsigned_t v) { return value(dom_.number_unsigned(v)); }
  bool number_float(number_float_t v, const string_t& text) {
    return value(dom_.number_float(v, text));
  }
  bool string(string_t& v) { return value(dom_.string(v)); }
  bool binary(binary_t& v) { return value(dom_.binary(v)); }

  bool start_object(std::size_t size) {
    push(false);
    return dom_.start_object(size);
  }
  bool key(string_t& k) {
    Frame& f = frames_[depth_ - 1];
    f.key = k;
    if (!f.insert_key()) {
      throw InputError(source_, path(),
                       "duplicate key (the JSON object repeats it; one would be ignored)");
    }
    return dom_.key(k);
  }
  bool end_object() {
    --depth_;
    return value(dom_.end_object());
  }
  bool start_array(std::size_t size) {
    push(true);
    return dom_.start_array(size);
  }
  bool end_array() {
    --depth_;
    return value(dom_.end_array());
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& last_token, const Exception& e) {
    return dom_.parse_error(position, last_token, e);  // throws e
  }

  /// Where the parser is: "$.edges[3].task" (the first levels only when nested deeply).
  std::string path() const {
    constexpr std::size_t kShown = 12;
    std::string out = "$";
    for (std::size_t d = 0; d < depth_ && d < kShown; ++d) {
      const Frame& f = frames_[d];
      if (f.array) {
        out += fmt::format("[{}]", f.index);
      } else if (!f.key.empty()) {
        out += "." + f.key;
      }
    }
    if (depth_ > kShown) out += "...";
    return out;
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
    std::vector<std::string> keys;         // small objects: linear search
    std::unordered_set<std::string> many;  // objects with many keys

    void reset(bool is_array) {
      array = is_array;
      index = 0;
      key.clear();
      keys.clear();
      if (!many.empty()) many = {};
    }
    bool insert_key() {
      if (keys.size() < 16) {
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) return false;
        keys.push_back(key);
        return true;
      }
      if (many.empty()) many.insert(keys.begin(), keys.end());
      return many.insert(key).second;
    }
  };

  void push(bool array) {
    if (depth_ == kMaxDepth) {
      throw InputError(source_, path(),
                       fmt::format("JSON nested deeper than {} levels", kMaxDepth));
    }
    if (depth_ == frames_.size()) frames_.emplace_back();
    frames_[depth_].reset(array);
    ++depth_;
  }

  // A value (or a closed container) completes an element of the enclosing array.
  bool value(bool keep) {
    if (depth_ > 0 && frames_[depth_ - 1].array) ++frames_[depth_ - 1].index;
    return keep;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::string source_;
  std::vector<Frame> frames_;
  std::size_t depth_ = 0;
};

json task_to_json(const TaskSpec& t) {
  json j = {{"priority", t.priority}, {"risk", t.risk}, {"duration", t.duration}};
  if (!t.id.empty()) j["id"] = t.id;
  return j;
}

json id_to_json(const std::string& id, bool numeric) { return id_json(id, numeric); }

}  // namespace

json parse_json_text(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(source, "", "empty file, expected a JSON document");
  }
  json doc;
  StrictSax check(doc, source);
  try {
    json::sax_parse(text, &check);
    return doc;
  } catch (const json::parse_error& e) {
    // nlohmann's message names line and column; keep its explanation, drop its prefix.
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw InputError(source, check.path(),
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {
    // A number too large for a double ("1e400") is an out_of_range error, not a parse error.
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(source, check.path(),
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

MissionSpec mission_spec_from_json(const json& doc, const std::string& source) {
  const JsonObject root(doc, source, "$");
  // The format first: a route file or another document given by mistake is named as such,
  // not reported as a list of unknown keys.
  const std::string format = root.string("format");
  if (format != kMissionFormat) {
    root.fail("$.format", fmt::format("expected \"{}\", got \"{}\"", kMissionFormat, format));
  }
  root.allow_only({"format", "name", "description", "vehicle", "time_available", "start",
                   "destination", "waypoints", "edges", "allow_transit", "origin", "currents",
                   "no_go_zones", "bathymetry", "energy"});
  MissionSpec spec;
  spec.source = source;
  spec.name = root.has("name") ? root.string("name") : std::string("unnamed");
  if (root.has("description")) spec.description = root.string("description");
  const JsonObject vehicle = root.object("vehicle");
  vehicle.allow_only({"speed", "name"});
  spec.speed = vehicle.number("speed");
  spec.time_available = root.number("time_available");
  spec.start = json_id(root.at("start"), source, "$.start");
  spec.destination = json_id(root.at("destination"), source, "$.destination");
  spec.allow_transit = root.boolean_or("allow_transit", false);
  if (root.has("origin")) spec.origin = parse_origin(root.object("origin"));
  for (const char* key : kEnvironmentKeys) {
    if (root.has(key)) spec.environment[key] = root.at(key).dump();
  }

  const json& waypoints = root.array("waypoints");
  spec.waypoints.reserve(waypoints.size());
  int geo_count = 0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    spec.waypoints.push_back(
        parse_waypoint({waypoints[i], source, fmt::format("$.waypoints[{}]", i)}));
    geo_count += spec.waypoints.back().geo ? 1 : 0;
  }
  if (geo_count != 0 && geo_count != static_cast<int>(spec.waypoints.size())) {
    root.fail("$.waypoints",
              fmt::format("mixed frames: {} of {} waypoints use lat/lon, the others x/y", geo_count,
                          spec.waypoints.size()));
  }
  if (geo_count != 0 && !spec.origin) {
    root.fail("$.origin", "waypoints in lat/lon need a mission origin {\"lat\": .., \"lon\": ..}");
  }
  const json& edges = root.array("edges");
  spec.edges.reserve(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    spec.edges.push_back(parse_edge({edges[k], source, fmt::format("$.edges[{}]", k)}));
  }
  return spec;
}

MissionSpec mission_spec_from_text(const std::string& text, const std::string& source) {
  return mission_spec_from_json(parse_json_text(text, source), source);
}

Mission read_mission_json(const std::string& path) {
  return Mission(mission_spec_from_json(parse_json_text(read_text_file(path), path), path));
}

json mission_spec_to_json(const MissionSpec& spec) {
  json doc;
  doc["format"] = kMissionFormat;
  doc["name"] = spec.name;
  if (!spec.description.empty()) doc["description"] = spec.description;
  doc["vehicle"] = {{"speed", spec.speed}};
  doc["time_available"] = spec.time_available;
  auto numeric_of = [&](const std::string& id) {
    for (const auto& w : spec.waypoints) {
      if (w.id == id) return w.numeric_id;
    }
    return false;
  };
  doc["start"] = id_to_json(spec.start, numeric_of(spec.start));
  doc["destination"] = id_to_json(spec.destination, numeric_of(spec.destination));
  if (spec.allow_transit) doc["allow_transit"] = true;
  if (spec.origin) doc["origin"] = {{"lat", spec.origin->lat}, {"lon", spec.origin->lon}};
  for (const auto& [key, text] : spec.environment) doc[key] = json::parse(text);
  json wps = json::array();
  std::unordered_map<std::string, bool> numeric;
  for (const auto& w : spec.waypoints) {
    json j = {{"id", id_to_json(w.id, w.numeric_id)}};
    numeric[w.id] = w.numeric_id;
    if (w.geo) {
      j["lat"] = w.geo->lat;
      j["lon"] = w.geo->lon;
      j["depth"] = w.geo->depth;
    } else {
      j["x"] = w.x;
      j["y"] = w.y;
      j["z"] = w.z;
    }
    if (w.task) j["task"] = task_to_json(*w.task);
    wps.push_back(std::move(j));
  }
  doc["waypoints"] = std::move(wps);
  json edges = json::array();
  for (const auto& e : spec.edges) {
    json j = {{"from", id_to_json(e.from, numeric[e.from])},
              {"to", id_to_json(e.to, numeric[e.to])}};
    if (e.task) j["task"] = task_to_json(*e.task);
    edges.push_back(std::move(j));
  }
  doc["edges"] = std::move(edges);
  return doc;
}

}  // namespace auvplan
