#include "auvplan/io/mission_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <unordered_set>
#include <vector>

#include "auvplan/io/file_chunks.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/json_reader.hpp"
#include "auvplan/io/task_json.hpp"
#include "auvplan/model/errors.hpp"
#include "io/environment_json.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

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
  if (o.has("task")) w.task = task_from_json(o.object("task"));
  return w;
}

EdgeSpec parse_edge(const JsonObject& o) {
  o.allow_only({"from", "to", "task"});
  EdgeSpec e;
  e.from = json_id(o.at("from"), o.source(), o.path("from"));
  e.to = json_id(o.at("to"), o.source(), o.path("to"));
  if (o.has("task")) {
    if (o.at("task").is_null()) return e;
    e.task = task_from_json(o.object("task"));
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

// The two arrays that grow with the mission (waypoints, edges: 499 500 of them at 1000
// waypoints) are converted element by element while the file is parsed, so no DOM of the
// whole document is ever built. A conversion error is kept, not thrown, until the whole
// file has been parsed and the checks before it have run: the first error reported is the
// one reading the complete document would have reported (a syntax error anywhere, then
// the checks in mission_spec_from_json's order).
class ArrayStreamer {
 public:
  enum Array { kWaypoints = 0, kEdges = 1, kNone = 2 };

  explicit ArrayStreamer(std::string source) : source_(std::move(source)) {}

  static Array which(const std::string& key) {
    if (key == "waypoints") return kWaypoints;
    if (key == "edges") return kEdges;
    return kNone;
  }

  void started(Array a) { streamed_[a] = true; }

  void element(Array a, std::size_t index, const json& value) {
    if (error_[a]) return;
    try {
      if (a == kWaypoints) {
        waypoints_.push_back(
            parse_waypoint({value, source_, fmt::format("$.waypoints[{}]", index)}));
        geo_count_ += waypoints_.back().geo ? 1 : 0;
      } else {
        edges_.push_back(parse_edge({value, source_, fmt::format("$.edges[{}]", index)}));
      }
    } catch (const InputError&) {
      error_[a] = std::current_exception();
    }
  }

  /// Whether the array was streamed (the document then holds an empty placeholder).
  bool streamed(Array a) const { return streamed_[a]; }
  /// Rethrows the array's first conversion error, if any.
  void check(Array a) const {
    if (error_[a]) std::rethrow_exception(error_[a]);
  }

  std::vector<WaypointSpec>& waypoints() { return waypoints_; }
  std::vector<EdgeSpec>& edges() { return edges_; }
  int geo_count() const { return geo_count_; }

 private:
  std::string source_;
  bool streamed_[2] = {false, false};
  std::exception_ptr error_[2];
  std::vector<WaypointSpec> waypoints_;
  std::vector<EdgeSpec> edges_;
  int geo_count_ = 0;
};

// What nlohmann's parser lets through but a strict reader must not: a repeated key in an
// object (the last would silently win, hiding a typo or a merge accident) and nesting so
// deep that recursive code (dump, copies) could overflow the stack. A SAX handler that
// checks both, tracks the JSON path for error messages, and builds the document with
// nlohmann's own DOM builder. (nlohmann's parser-callback API would be simpler but scans
// the parent array after every object, quadratic in the number of edges.) Given an
// ArrayStreamer, the root's "waypoints" and "edges" arrays are not kept: each element is
// built as a DOM of its own, handed over and dropped.
class StrictSax {
 public:
  static constexpr std::size_t kMaxDepth = 256;
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  StrictSax(json& result, std::string source, ArrayStreamer* streamer = nullptr)
      : dom_(result, true), source_(std::move(source)), streamer_(streamer) {}

  bool null() {
    begin_element();
    return value(target().null());
  }
  bool boolean(bool v) {
    begin_element();
    return value(target().boolean(v));
  }
  bool number_integer(number_integer_t v) {
    begin_element();
    return value(target().number_integer(v));
  }
  bool number_unsigned(number_unsigned_t v) {
    begin_element();
    return value(target().number_unsigned(v));
  }
  bool number_float(number_float_t v, const string_t& text) {
    begin_element();
    return value(target().number_float(v, text));
  }
  bool string(string_t& v) {
    begin_element();
    return value(target().string(v));
  }
  bool binary(binary_t& v) {
    begin_element();
    return value(target().binary(v));
  }

  bool start_object(std::size_t size) {
    begin_element();
    push(false);
    return target().start_object(size);
  }
  bool key(string_t& k) {
    Frame& f = frames_[depth_ - 1];
    f.key = k;
    if (!f.insert_key()) {
      throw InputError(source_, path(),
                       "duplicate key (the JSON object repeats it; one would be ignored)");
    }
    return target().key(k);
  }
  bool end_object() {
    --depth_;
    return value(target().end_object());
  }
  bool start_array(std::size_t size) {
    begin_element();
    // An array value of a root key the streamer takes: keep an empty placeholder instead.
    ArrayStreamer::Array a = ArrayStreamer::kNone;
    if (streamer_ != nullptr && depth_ == 1 && !frames_[0].array) {
      a = ArrayStreamer::which(frames_[0].key);
    }
    push(true);
    if (a != ArrayStreamer::kNone) {
      streaming_ = a;
      streamer_->started(a);
      return dom_.start_array(size);
    }
    return target().start_array(size);
  }
  bool end_array() {
    --depth_;
    if (streaming_ != ArrayStreamer::kNone && depth_ == 1) {
      streaming_ = ArrayStreamer::kNone;
      return value(dom_.end_array());
    }
    return value(target().end_array());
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
    if (depth_ > 0 && frames_[depth_ - 1].array) {
      if (element_dom_ && depth_ == 2) {
        // An element of the streamed array is complete: convert it and drop its DOM.
        element_dom_.reset();
        streamer_->element(streaming_, frames_[1].index, element_);
        element_ = json();
      }
      ++frames_[depth_ - 1].index;
    }
    return keep;
  }

  // Directly inside a streamed array, a value starts an element with a DOM of its own.
  void begin_element() {
    if (streaming_ != ArrayStreamer::kNone && depth_ == 2 && !element_dom_) {
      element_dom_.emplace(element_, true);
    }
  }

  nlohmann::detail::json_sax_dom_parser<json>& target() {
    return element_dom_ ? *element_dom_ : dom_;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::string source_;
  std::vector<Frame> frames_;
  std::size_t depth_ = 0;
  ArrayStreamer* streamer_ = nullptr;
  ArrayStreamer::Array streaming_ = ArrayStreamer::kNone;
  json element_;
  std::optional<nlohmann::detail::json_sax_dom_parser<json>> element_dom_;
};

json id_to_json(const std::string& id, bool numeric) { return id_json(id, numeric); }

// Runs `parse(sax)` (one json::sax_parse call) with the strict checks; syntax errors become
// InputErrors naming line, column and the JSON path reached.
template <class Parse>
json parse_strict(const std::string& source, ArrayStreamer* streamer, Parse&& parse) {
  json doc;
  StrictSax check(doc, source, streamer);
  try {
    parse(check);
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

[[noreturn]] void empty_file(const std::string& source) {
  throw InputError(source, "", "empty file, expected a JSON document");
}

bool blank_text(const std::string& text) {
  return text.find_first_not_of(" \t\r\n") == std::string::npos;
}

json parse_text(const std::string& text, const std::string& source, ArrayStreamer* streamer) {
  if (blank_text(text)) empty_file(source);
  return parse_strict(source, streamer, [&](StrictSax& sax) { json::sax_parse(text, &sax); });
}

MissionSpec spec_from_json(const json& doc, const std::string& source, ArrayStreamer* streamed,
                           const MissionReadOptions& options);

}  // namespace

json parse_json_text(const std::string& text, const std::string& source) {
  return parse_text(text, source, nullptr);
}

MissionSpec mission_spec_from_json(const json& doc, const std::string& source,
                                   const MissionReadOptions& options) {
  return spec_from_json(doc, source, nullptr, options);
}

namespace {

// `streamed`: the arrays already converted while parsing (the document holds empty
// placeholders for them).
MissionSpec spec_from_json(const json& doc, const std::string& source, ArrayStreamer* streamed,
                           const MissionReadOptions& options) {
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

  const json& waypoints = root.array("waypoints");
  int geo_count = 0;
  if (streamed != nullptr && streamed->streamed(ArrayStreamer::kWaypoints)) {
    streamed->check(ArrayStreamer::kWaypoints);
    spec.waypoints = std::move(streamed->waypoints());
    geo_count = streamed->geo_count();
  } else {
    spec.waypoints.reserve(waypoints.size());
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      spec.waypoints.push_back(
          parse_waypoint({waypoints[i], source, fmt::format("$.waypoints[{}]", i)}));
      geo_count += spec.waypoints.back().geo ? 1 : 0;
    }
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
  if (streamed != nullptr && streamed->streamed(ArrayStreamer::kEdges)) {
    streamed->check(ArrayStreamer::kEdges);
    spec.edges = std::move(streamed->edges());
    // Grown by doubling, up to half of it unused; trimmed now, while the Mission's
    // matrices do not exist yet, so the copy adds nothing to the peak.
    spec.edges.shrink_to_fit();
  } else {
    spec.edges.reserve(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k) {
      spec.edges.push_back(parse_edge({edges[k], source, fmt::format("$.edges[{}]", k)}));
    }
  }
  // Last, so that a document's structure is reported before its environment's contents.
  if (options.refuse_files) refuse_environment_files(root);
  spec.environment = environment_from_json(root, spec.origin.has_value());
  return spec;
}

}  // namespace

MissionSpec mission_spec_from_text(const std::string& text, const std::string& source,
                                   const MissionReadOptions& options) {
  ArrayStreamer streamer(source);
  const json doc = parse_text(text, source, &streamer);
  return spec_from_json(doc, source, &streamer, options);
}

MissionSpec read_mission_spec_file(const std::string& path, const MissionReadOptions& options) {
  // Pipes and devices cannot be rewound: read them whole, with read_text_file's checks.
  if (!FileChunks::is_regular(path)) {
    return mission_spec_from_text(read_text_file(path), path, options);
  }
  FileChunks file(path);
  if (file.blank()) empty_file(path);
  ArrayStreamer streamer(path);
  const json doc = parse_strict(
      path, &streamer, [&](StrictSax& sax) { json::sax_parse(file.begin(), file.end(), &sax); });
  return spec_from_json(doc, path, &streamer, options);
}

Mission read_mission_json(const std::string& path) { return Mission(read_mission_spec_file(path)); }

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
  environment_to_json(spec.environment, doc);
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
