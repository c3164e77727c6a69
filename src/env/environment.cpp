#include "auvplan/env/environment.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

json section_json(const MissionSpec& spec, const std::string& key) {
  // The parser stored text it had parsed itself, so this cannot fail on valid input.
  return json::parse(spec.environment.at(key));
}

const LocalFrame& need_frame(const Environment& env, const MissionSpec& spec,
                             const std::string& path, const char* what) {
  if (!env.frame) {
    throw InputError(spec.source, path,
                     fmt::format("{} needs the mission origin {{\"lat\": .., \"lon\": ..}}", what));
  }
  return *env.frame;
}

// The sub-segment length of an integral along each leg. Bounded below so that the number of
// samples (leg length / step) stays countable: 1e-5 m took minutes, 1e-300 overflowed the count.
double step_length(const JsonObject& o, const char* key) {
  constexpr double kMinStep = 1.0;
  constexpr double kMaxStep = 1e5;
  const double v = o.number_or(key, 100.0);
  if (!(v >= kMinStep && v <= kMaxStep)) {
    o.fail(o.path(key),
           fmt::format("must be between {} and {} metres, got {}", kMinStep, kMaxStep, v));
  }
  return v;
}

void parse_currents(const MissionSpec& spec, Environment& env) {
  const json doc = section_json(spec, "currents");
  const JsonObject o(doc, spec.source, "$.currents");
  const std::string type = o.string("type");
  if (type == "uniform") {
    o.allow_only({"type", "east", "north", "step"});
    const double east = o.number("east");
    const double north = o.number("north");
    env.current_step = step_length(o, "step");
    env.current = CurrentField::uniform(east, north);
    env.current_description = fmt::format("uniform {:.3g} m/s east, {:.3g} m/s north", east, north);
    return;
  }
  if (type != "netcdf") {
    o.fail(o.path("type"), fmt::format("expected \"uniform\" or \"netcdf\", got \"{}\"", type));
  }
  o.allow_only({"type", "file", "u", "v", "depth_interpolation", "step"});
  const LocalFrame& frame = need_frame(env, spec, "$.currents", "a gridded current");
  const std::string file = resolve_mission_path(spec, o.string("file"));
  auto pick = [&](const char* key, const std::vector<std::string>& names) {
    if (o.has(key)) return o.string(key);
    const std::string found = find_netcdf_variable(file, names, spec.source, o.path("file"));
    if (found.empty()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      o.fail(o.path(key), fmt::format("no {} variable found in \"{}\" (tried {}); name it here",
                                      key, file, list));
    }
    return found;
  };
  const std::string u_name = pick("u", {"uo", "water_u", "u", "eastward_sea_water_velocity", "U"});
  const std::string v_name = pick("v", {"vo", "water_v", "v", "northward_sea_water_velocity", "V"});
  DepthInterpolation mode = DepthInterpolation::Linear;
  if (o.has("depth_interpolation")) {
    const std::string m = o.string("depth_interpolation");
    if (m == "nearest") {
      mode = DepthInterpolation::Nearest;
    } else if (m != "linear") {
      o.fail(o.path("depth_interpolation"),
             fmt::format("expected \"linear\" or \"nearest\", got \"{}\"", m));
    }
  }
  env.current_step = step_length(o, "step");
  GeoGrid u = read_netcdf_grid(file, u_name, spec.source, o.path("file"));
  GeoGrid v = read_netcdf_grid(file, v_name, spec.source, o.path("file"));
  if (u.lat != v.lat || u.lon != v.lon || u.depth != v.depth) {
    o.fail(o.path("file"), fmt::format("\"{}\" and \"{}\" are on different grids", u_name, v_name));
  }
  if (u.had_time) {
    env.notes.push_back(fmt::format(
        "currents: \"{}\" has a time dimension; its first step is used (time-varying currents "
        "are not supported yet)",
        file));
  }
  env.current_description = fmt::format(
      "gridded from {} ({}/{}, {} x {} lat/lon{}, depth {})", file, u_name, v_name, u.lat.size(),
      u.lon.size(), u.depth.empty() ? "" : fmt::format(" x {} depths", u.depth.size()),
      mode == DepthInterpolation::Linear ? "linear" : "nearest");
  env.current = CurrentField::gridded(std::move(u), std::move(v), frame, mode);
}

LocalPoint parse_vertex(const JsonObject& o, const MissionSpec& spec, const Environment& env,
                        bool& geo) {
  if (o.has("lat") || o.has("lon")) {
    o.allow_only({"lat", "lon"});
    geo = true;
    const double lat = o.number("lat");
    const double lon = o.number("lon");
    if (lat < -90.0 || lat > 90.0)
      o.fail(o.path("lat"), fmt::format("must be in [-90, 90], got {}", lat));
    const LocalFrame& frame = need_frame(env, spec, o.path(), "a zone in lat/lon");
    const LocalPoint p = frame.to_local({lat, lon, 0.0});
    return {p.x, p.y, 0.0};
  }
  o.allow_only({"x", "y"});
  geo = false;
  return {o.number("x"), o.number("y"), 0.0};
}

void parse_zones(const MissionSpec& spec, Environment& env) {
  const json doc = section_json(spec, "no_go_zones");
  if (!doc.is_array()) {
    throw InputError(spec.source, "$.no_go_zones",
                     "expected an array of zones, got " + json_type_name(doc));
  }
  for (std::size_t z = 0; z < doc.size(); ++z) {
    const JsonObject o(doc[z], spec.source, fmt::format("$.no_go_zones[{}]", z));
    o.allow_only({"name", "polygon", "min_depth", "max_depth"});
    NoGoZone zone;
    zone.name = o.has("name") ? o.string("name") : fmt::format("zone {}", z);
    const json& poly = o.array("polygon");
    if (poly.size() < 3)
      o.fail(o.path("polygon"), fmt::format("needs at least 3 vertices, got {}", poly.size()));
    bool first_geo = false;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      bool geo = false;
      const JsonObject v(poly[k], spec.source, fmt::format("{}[{}]", o.path("polygon"), k));
      zone.polygon.push_back(parse_vertex(v, spec, env, geo));
      if (k == 0) first_geo = geo;
      if (geo != first_geo)
        v.fail(v.path(), "mixed frames: give every vertex as lat/lon or every one as x/y");
    }
    zone.min_depth = o.number_or("min_depth", 0.0);
    zone.max_depth = o.number_or("max_depth", std::numeric_limits<double>::infinity());
    if (zone.min_depth < 0.0)
      o.fail(o.path("min_depth"), fmt::format("must be >= 0, got {}", zone.min_depth));
    if (zone.max_depth < zone.min_depth) {
      o.fail(o.path("max_depth"),
             fmt::format("must be >= min_depth ({}), got {}", zone.min_depth, zone.max_depth));
    }
    env.zones.push_back(std::move(zone));
  }
}

void parse_bathymetry(const MissionSpec& spec, Environment& env) {
  const json doc = section_json(spec, "bathymetry");
  const JsonObject o(doc, spec.source, "$.bathymetry");
  o.allow_only({"file", "variable", "min_altitude", "step"});
  need_frame(env, spec, "$.bathymetry", "a bathymetry grid");
  Bathymetry b;
  b.file = resolve_mission_path(spec, o.string("file"));
  std::string var;
  if (o.has("variable")) {
    var = o.string("variable");
  } else {
    var = find_netcdf_variable(b.file, {"elevation", "z", "Band1", "topo", "depth"}, spec.source,
                               o.path("file"));
    if (var.empty()) {
      o.fail(o.path("variable"),
             fmt::format("no elevation variable found in \"{}\" (tried elevation, z, Band1, topo, "
                         "depth); name it here",
                         b.file));
    }
  }
  b.min_altitude = o.number("min_altitude");
  if (b.min_altitude < 0.0)
    o.fail(o.path("min_altitude"), fmt::format("must be >= 0, got {}", b.min_altitude));
  b.step = step_length(o, "step");
  b.grid = read_netcdf_grid(b.file, var, spec.source, o.path("file"));
  if (!b.grid.depth.empty() && b.grid.depth.size() > 1) {
    o.fail(o.path("file"), fmt::format("\"{}\" has depth levels; a bathymetry grid is 2-D", var));
  }
  if (var == "depth") {
    // A "depth" grid is positive down; store it as elevation like GEBCO.
    for (double& v : b.grid.values) v = -v;
  }
  env.bathymetry = std::move(b);
}

void parse_energy(const MissionSpec& spec, Environment& env) {
  const json doc = section_json(spec, "energy");
  const JsonObject o(doc, spec.source, "$.energy");
  o.allow_only({"battery_wh", "hotel_w", "propulsion"});
  EnergyModel e;
  e.battery_wh = o.number("battery_wh");
  if (!(e.battery_wh > 0.0))
    o.fail(o.path("battery_wh"), fmt::format("must be > 0, got {}", e.battery_wh));
  e.hotel_w = o.number_or("hotel_w", 0.0);
  if (e.hotel_w < 0.0) o.fail(o.path("hotel_w"), fmt::format("must be >= 0, got {}", e.hotel_w));
  const JsonObject p = o.object("propulsion");
  if (p.has("k")) {
    p.allow_only({"k"});
    e.k = p.number("k");
    if (e.k < 0.0) p.fail(p.path("k"), fmt::format("must be >= 0, got {}", e.k));
  } else if (p.has("table")) {
    p.allow_only({"table"});
    const json& table = p.array("table");
    if (table.empty()) p.fail(p.path("table"), "needs at least one {\"speed\", \"power_w\"} row");
    for (std::size_t k = 0; k < table.size(); ++k) {
      const JsonObject row(table[k], spec.source, fmt::format("{}[{}]", p.path("table"), k));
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
  if (!e.in_range(spec.speed)) {
    p.fail(p.path("table"),
           fmt::format("vehicle speed {} m/s is outside the table's speeds [{}, {}]", spec.speed,
                       e.table.front().first, e.table.back().first));
  }
  if (!(e.hotel_w + e.propulsion_w(spec.speed) > 0.0)) {
    o.fail(o.path(), "hotel plus propulsion power must be > 0 at the vehicle speed");
  }
  env.energy = e;
}

}  // namespace

std::string resolve_mission_path(const MissionSpec& spec, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return file;
  const std::filesystem::path dir = std::filesystem::path(spec.source).parent_path();
  if (spec.source.empty() || spec.source.front() == '<') return file;
  return (dir / p).lexically_normal().string();
}

Environment parse_environment(const MissionSpec& spec) {
  Environment env;
  if (spec.origin) env.frame.emplace(*spec.origin);
  if (spec.environment.count("currents") != 0) parse_currents(spec, env);
  if (spec.environment.count("no_go_zones") != 0) parse_zones(spec, env);
  if (spec.environment.count("bathymetry") != 0) parse_bathymetry(spec, env);
  if (spec.environment.count("energy") != 0) parse_energy(spec, env);
  return env;
}

}  // namespace auvplan
