#include "io/environment_json.hpp"

#include <fmt/format.h>

#include <limits>
#include <string>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

void need_origin(const JsonObject& o, bool has_origin, const std::string& path, const char* what) {
  if (!has_origin) {
    o.fail(path, fmt::format("{} needs the mission origin {{\"lat\": .., \"lon\": ..}}", what));
  }
}

// The sub-segment length of an integral along each leg. Bounded below so that the number of
// samples (leg length / step) stays countable: 1e-5 m took minutes, 1e-300 overflowed the count.
std::optional<double> step_length(const JsonObject& o, const char* key) {
  constexpr double kMinStep = 1.0;
  constexpr double kMaxStep = 1e5;
  const std::optional<double> v = o.optional_number(key);
  if (v && !(*v >= kMinStep && *v <= kMaxStep)) {
    o.fail(o.path(key),
           fmt::format("must be between {} and {} metres, got {}", kMinStep, kMaxStep, *v));
  }
  return v;
}

CurrentsSpec currents_from_json(const JsonObject& o, bool has_origin) {
  CurrentsSpec c;
  const std::string type = o.string("type");
  if (type == "uniform") {
    o.allow_only({"type", "east", "north", "step"});
    c.type = CurrentsSpec::Type::Uniform;
    c.east = o.number("east");
    c.north = o.number("north");
    c.step = step_length(o, "step");
    return c;
  }
  if (type != "netcdf") {
    o.fail(o.path("type"), fmt::format("expected \"uniform\" or \"netcdf\", got \"{}\"", type));
  }
  o.allow_only({"type", "file", "u", "v", "depth_interpolation", "step"});
  c.type = CurrentsSpec::Type::Netcdf;
  need_origin(o, has_origin, "$.currents", "a gridded current");
  c.file = o.string("file");
  c.u = o.optional_string("u");
  c.v = o.optional_string("v");
  if (o.has("depth_interpolation")) {
    const std::string m = o.string("depth_interpolation");
    if (m == "nearest") {
      c.depth_interpolation = DepthInterpolation::Nearest;
    } else if (m == "linear") {
      c.depth_interpolation = DepthInterpolation::Linear;
    } else {
      o.fail(o.path("depth_interpolation"),
             fmt::format("expected \"linear\" or \"nearest\", got \"{}\"", m));
    }
  }
  c.step = step_length(o, "step");
  return c;
}

ZoneVertexSpec vertex_from_json(const JsonObject& o, bool has_origin) {
  ZoneVertexSpec v;
  if (o.has("lat") || o.has("lon")) {
    o.allow_only({"lat", "lon"});
    v.geo = true;
    v.lat = o.number("lat");
    v.lon = o.number("lon");
    if (v.lat < -90.0 || v.lat > 90.0)
      o.fail(o.path("lat"), fmt::format("must be in [-90, 90], got {}", v.lat));
    need_origin(o, has_origin, o.path(), "a zone in lat/lon");
    return v;
  }
  o.allow_only({"x", "y"});
  v.x = o.number("x");
  v.y = o.number("y");
  return v;
}

std::vector<NoGoZoneSpec> zones_from_json(const json& doc, const std::string& source,
                                          bool has_origin) {
  if (!doc.is_array()) {
    throw InputError(source, "$.no_go_zones",
                     "expected an array of zones, got " + json_type_name(doc));
  }
  std::vector<NoGoZoneSpec> zones;
  for (std::size_t z = 0; z < doc.size(); ++z) {
    const JsonObject o(doc[z], source, fmt::format("$.no_go_zones[{}]", z));
    o.allow_only({"name", "polygon", "min_depth", "max_depth"});
    NoGoZoneSpec zone;
    zone.name = o.optional_string("name");
    const json& poly = o.array("polygon");
    if (poly.size() < 3)
      o.fail(o.path("polygon"), fmt::format("needs at least 3 vertices, got {}", poly.size()));
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const JsonObject v(poly[k], source, fmt::format("{}[{}]", o.path("polygon"), k));
      zone.polygon.push_back(vertex_from_json(v, has_origin));
      if (zone.polygon.back().geo != zone.polygon.front().geo)
        v.fail(v.path(), "mixed frames: give every vertex as lat/lon or every one as x/y");
    }
    zone.min_depth = o.optional_number("min_depth");
    zone.max_depth = o.optional_number("max_depth");
    const double min_depth = zone.min_depth.value_or(0.0);
    const double max_depth = zone.max_depth.value_or(std::numeric_limits<double>::infinity());
    if (min_depth < 0.0)
      o.fail(o.path("min_depth"), fmt::format("must be >= 0, got {}", min_depth));
    if (max_depth < min_depth) {
      o.fail(o.path("max_depth"),
             fmt::format("must be >= min_depth ({}), got {}", min_depth, max_depth));
    }
    zones.push_back(std::move(zone));
  }
  return zones;
}

BathymetrySpec bathymetry_from_json(const JsonObject& o, bool has_origin) {
  o.allow_only({"file", "variable", "min_altitude", "step"});
  need_origin(o, has_origin, "$.bathymetry", "a bathymetry grid");
  BathymetrySpec b;
  b.file = o.string("file");
  b.variable = o.optional_string("variable");
  b.min_altitude = o.number("min_altitude");
  if (b.min_altitude < 0.0)
    o.fail(o.path("min_altitude"), fmt::format("must be >= 0, got {}", b.min_altitude));
  b.step = step_length(o, "step");
  return b;
}

EnergySpec energy_from_json(const JsonObject& o) {
  o.allow_only({"battery_wh", "hotel_w", "propulsion"});
  EnergySpec e;
  e.battery_wh = o.number("battery_wh");
  if (!(e.battery_wh > 0.0))
    o.fail(o.path("battery_wh"), fmt::format("must be > 0, got {}", e.battery_wh));
  e.hotel_w = o.optional_number("hotel_w");
  if (e.hotel_w && *e.hotel_w < 0.0)
    o.fail(o.path("hotel_w"), fmt::format("must be >= 0, got {}", *e.hotel_w));
  const JsonObject p = o.object("propulsion");
  if (p.has("k")) {
    p.allow_only({"k"});
    e.k = p.number("k");
    if (*e.k < 0.0) p.fail(p.path("k"), fmt::format("must be >= 0, got {}", *e.k));
  } else if (p.has("table")) {
    p.allow_only({"table"});
    const json& table = p.array("table");
    if (table.empty()) p.fail(p.path("table"), "needs at least one {\"speed\", \"power_w\"} row");
    for (std::size_t k = 0; k < table.size(); ++k) {
      const JsonObject row(table[k], o.source(), fmt::format("{}[{}]", p.path("table"), k));
      row.allow_only({"speed", "power_w"});
      const double s = row.number("speed");
      const double w = row.number("power_w");
      if (s < 0.0 || w < 0.0) row.fail(row.path(), "speed and power_w must be >= 0");
      if (!e.table.empty() && s <= e.table.back().first) {
        row.fail(row.path("speed"), "rows must be in strictly ascending speed");
      }
      e.table.emplace_back(s, w);
    }
  } else {
    p.fail(p.path(), "give {\"k\": ..} (P = k V^3) or {\"table\": [{\"speed\", \"power_w\"}, ..]}");
  }
  return e;
}

// Walks a section's JSON for a "file" key, depth first in document order.
void refuse_files(const json& v, const std::string& source, const std::string& path) {
  if (v.is_object()) {
    for (const auto& item : v.items()) {
      if (item.key() == "file") {
        throw InputError(source, path + ".file",
                         "the service reads no files; prepare this mission offline (auvplan solve) "
                         "or give the data inline");
      }
      refuse_files(item.value(), source, path + "." + item.key());
    }
  } else if (v.is_array()) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      refuse_files(v[k], source, fmt::format("{}[{}]", path, k));
    }
  }
}

void put_step(json& j, const std::optional<double>& step) {
  if (step) j["step"] = *step;
}

}  // namespace

EnvironmentSpec environment_from_json(const JsonObject& root, bool has_origin) {
  EnvironmentSpec env;
  if (root.has("currents")) env.currents = currents_from_json(root.object("currents"), has_origin);
  if (root.has("no_go_zones")) {
    env.no_go_zones = zones_from_json(root.at("no_go_zones"), root.source(), has_origin);
  }
  if (root.has("bathymetry")) {
    env.bathymetry = bathymetry_from_json(root.object("bathymetry"), has_origin);
  }
  if (root.has("energy")) env.energy = energy_from_json(root.object("energy"));
  return env;
}

void refuse_environment_files(const JsonObject& root) {
  for (const char* key : {"bathymetry", "currents", "energy", "no_go_zones"}) {
    if (root.has(key)) refuse_files(root.at(key), root.source(), std::string("$.") + key);
  }
}

void environment_to_json(const EnvironmentSpec& env, json& doc) {
  if (const auto& c = env.currents) {
    json j;
    if (c->type == CurrentsSpec::Type::Uniform) {
      j = {{"type", "uniform"}, {"east", c->east}, {"north", c->north}};
    } else {
      j = {{"type", "netcdf"}, {"file", c->file}};
      if (c->u) j["u"] = *c->u;
      if (c->v) j["v"] = *c->v;
      if (c->depth_interpolation) {
        j["depth_interpolation"] =
            *c->depth_interpolation == DepthInterpolation::Nearest ? "nearest" : "linear";
      }
    }
    put_step(j, c->step);
    doc["currents"] = std::move(j);
  }
  if (env.no_go_zones) {
    json zones = json::array();
    for (const auto& z : *env.no_go_zones) {
      json poly = json::array();
      for (const auto& v : z.polygon) {
        poly.push_back(v.geo ? json{{"lat", v.lat}, {"lon", v.lon}} : json{{"x", v.x}, {"y", v.y}});
      }
      json j = {{"polygon", std::move(poly)}};
      if (z.name) j["name"] = *z.name;
      if (z.min_depth) j["min_depth"] = *z.min_depth;
      if (z.max_depth) j["max_depth"] = *z.max_depth;
      zones.push_back(std::move(j));
    }
    doc["no_go_zones"] = std::move(zones);
  }
  if (const auto& b = env.bathymetry) {
    json j = {{"file", b->file}, {"min_altitude", b->min_altitude}};
    if (b->variable) j["variable"] = *b->variable;
    put_step(j, b->step);
    doc["bathymetry"] = std::move(j);
  }
  if (const auto& e = env.energy) {
    json j = {{"battery_wh", e->battery_wh}};
    if (e->hotel_w) j["hotel_w"] = *e->hotel_w;
    if (e->k) {
      j["propulsion"] = {{"k", *e->k}};
    } else {
      json table = json::array();
      for (const auto& [speed, power] : e->table) {
        table.push_back({{"speed", speed}, {"power_w", power}});
      }
      j["propulsion"] = {{"table", std::move(table)}};
    }
    doc["energy"] = std::move(j);
  }
}

}  // namespace auvplan
