#include "auvplan/env/environment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

constexpr double kDefaultStep = 100.0;

// The reader checked that the sections needing a frame have an origin; a spec built in code
// may not have one.
const LocalFrame& need_frame(const Environment& env, const MissionSpec& spec,
                             const std::string& path, const char* what) {
  if (!env.frame) {
    throw InputError(spec.source, path,
                     fmt::format("{} needs the mission origin {{\"lat\": .., \"lon\": ..}}", what));
  }
  return *env.frame;
}

std::string name_list(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// Where the mission's legs and its route plot can sample a grid: the square the plot frames
// (waypoints and zone vertices, a little wider than their larger extent) mapped to lat/lon
// along its sides, and the waypoints' depths. The grid reader adds cells beyond it; a leg
// is straight in the local frame, so it stays inside the square. nullopt: no waypoints.
std::optional<GridRegion> mission_region(const MissionSpec& spec, const LocalFrame& frame) {
  if (spec.waypoints.empty()) return std::nullopt;
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -xmin;
  double ymin = xmin;
  double ymax = -xmin;
  GridRegion r;
  r.depth_min = xmin;
  r.depth_max = -xmin;
  auto grow = [&](const LocalPoint& p) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  };
  for (const auto& w : spec.waypoints) {
    const LocalPoint p = w.geo ? frame.to_local(*w.geo) : LocalPoint{w.x, w.y, w.z};
    grow(p);
    r.depth_min = std::min(r.depth_min, p.z);
    r.depth_max = std::max(r.depth_max, p.z);
  }
  if (spec.environment.no_go_zones) {
    for (const auto& zone : *spec.environment.no_go_zones) {
      for (const auto& v : zone.polygon) {
        grow(v.geo ? frame.to_local({v.lat, v.lon, 0.0}) : LocalPoint{v.x, v.y, 0.0});
      }
    }
  }
  // The plot's square is 1.08 times the larger extent; 1.1 keeps its edge inside.
  const double half = 0.55 * std::max({xmax - xmin, ymax - ymin, 1.0});
  const double cx = 0.5 * (xmin + xmax);
  const double cy = 0.5 * (ymin + ymax);
  const GeoPoint centre = frame.to_geo({cx, cy, 0.0});
  r.lat_min = r.lat_max = centre.lat;
  double west = 0.0;  // degrees from the centre's longitude, so that the seam does not matter
  double east = 0.0;
  constexpr int kPerSide = 64;
  for (int k = 0; k <= kPerSide; ++k) {
    const double t = -half + 2.0 * half * k / kPerSide;
    for (const LocalPoint& p :
         {LocalPoint{cx + t, cy - half, 0.0}, LocalPoint{cx + t, cy + half, 0.0},
          LocalPoint{cx - half, cy + t, 0.0}, LocalPoint{cx + half, cy + t, 0.0}}) {
      const GeoPoint g = frame.to_geo(p);
      r.lat_min = std::min(r.lat_min, g.lat);
      r.lat_max = std::max(r.lat_max, g.lat);
      const double d = std::remainder(g.lon - centre.lon, 360.0);
      west = std::min(west, d);
      east = std::max(east, d);
    }
  }
  r.lon_min = centre.lon + west;
  r.lon_max = centre.lon + east;
  return r;
}

void build_currents(const MissionSpec& spec, const CurrentsSpec& c, Environment& env) {
  env.current_step = c.step.value_or(kDefaultStep);
  if (c.type == CurrentsSpec::Type::Uniform) {
    env.current = CurrentField::uniform(c.east, c.north);
    env.current_description =
        fmt::format("uniform {:.3g} m/s east, {:.3g} m/s north", c.east, c.north);
    return;
  }
  const LocalFrame& frame = need_frame(env, spec, "$.currents", "a gridded current");
  const std::string file = resolve_mission_path(spec, c.file);
  auto pick = [&](const std::optional<std::string>& given, const char* key,
                  const std::vector<std::string>& names) {
    if (given) return *given;
    const std::string found = find_netcdf_variable(file, names, spec.source, "$.currents.file");
    if (found.empty()) {
      throw InputError(spec.source, std::string("$.currents.") + key,
                       fmt::format("no {} variable found in \"{}\" (tried {}); name it here", key,
                                   file, name_list(names)));
    }
    return found;
  };
  const std::string u_name =
      pick(c.u, "u", {"uo", "water_u", "u", "eastward_sea_water_velocity", "U"});
  const std::string v_name =
      pick(c.v, "v", {"vo", "water_v", "v", "northward_sea_water_velocity", "V"});
  const DepthInterpolation mode = c.depth_interpolation.value_or(DepthInterpolation::Linear);
  const std::optional<GridRegion> region = mission_region(spec, frame);
  GeoGrid u = read_netcdf_grid(file, u_name, spec.source, "$.currents.file", region);
  GeoGrid v = read_netcdf_grid(file, v_name, spec.source, "$.currents.file", region);
  if (u.lat != v.lat || u.lon != v.lon || u.depth != v.depth) {
    throw InputError(spec.source, "$.currents.file",
                     fmt::format("\"{}\" and \"{}\" are on different grids", u_name, v_name));
  }
  if (u.had_time) {
    env.notes.push_back(fmt::format(
        "currents: \"{}\" has a time dimension; its first step is used (time-varying currents "
        "are not supported yet)",
        file));
  }
  env.current_description =
      fmt::format("gridded from {} ({}/{}, {} x {} lat/lon{}, depth {})", file, u_name, v_name,
                  u.file_points[0], u.file_points[1],
                  u.file_points[2] == 0 ? "" : fmt::format(" x {} depths", u.file_points[2]),
                  mode == DepthInterpolation::Linear ? "linear" : "nearest");
  env.current = CurrentField::gridded(std::move(u), std::move(v), frame, mode);
}

void build_zones(const MissionSpec& spec, const std::vector<NoGoZoneSpec>& zones,
                 Environment& env) {
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const NoGoZoneSpec& s = zones[z];
    NoGoZone zone;
    zone.name = s.name ? *s.name : fmt::format("zone {}", z);
    for (std::size_t k = 0; k < s.polygon.size(); ++k) {
      const ZoneVertexSpec& v = s.polygon[k];
      if (!v.geo) {
        zone.polygon.push_back({v.x, v.y, 0.0});
        continue;
      }
      const LocalFrame& frame = need_frame(
          env, spec, fmt::format("$.no_go_zones[{}].polygon[{}]", z, k), "a zone in lat/lon");
      const LocalPoint p = frame.to_local({v.lat, v.lon, 0.0});
      zone.polygon.push_back({p.x, p.y, 0.0});
    }
    zone.min_depth = s.min_depth.value_or(0.0);
    zone.max_depth = s.max_depth.value_or(std::numeric_limits<double>::infinity());
    env.zones.push_back(std::move(zone));
  }
}

void build_bathymetry(const MissionSpec& spec, const BathymetrySpec& s, Environment& env) {
  const LocalFrame& frame = need_frame(env, spec, "$.bathymetry", "a bathymetry grid");
  Bathymetry b;
  b.file = resolve_mission_path(spec, s.file);
  std::string var;
  if (s.variable) {
    var = *s.variable;
  } else {
    var = find_netcdf_variable(b.file, {"elevation", "z", "Band1", "topo", "depth"}, spec.source,
                               "$.bathymetry.file");
    if (var.empty()) {
      throw InputError(
          spec.source, "$.bathymetry.variable",
          fmt::format("no elevation variable found in \"{}\" (tried elevation, z, Band1, topo, "
                      "depth); name it here",
                      b.file));
    }
  }
  b.min_altitude = s.min_altitude;
  b.step = s.step.value_or(kDefaultStep);
  b.grid =
      read_netcdf_grid(b.file, var, spec.source, "$.bathymetry.file", mission_region(spec, frame));
  if (!b.grid.depth.empty() && b.grid.depth.size() > 1) {
    throw InputError(spec.source, "$.bathymetry.file",
                     fmt::format("\"{}\" has depth levels; a bathymetry grid is 2-D", var));
  }
  if (var == "depth") {
    // A "depth" grid is positive down; store it as elevation like GEBCO.
    for (double& v : b.grid.values) v = -v;
  }
  env.bathymetry = std::move(b);
}

// The checks that need the vehicle's speed and the power model, not just the section.
void build_energy(const MissionSpec& spec, const EnergySpec& s, Environment& env) {
  EnergyModel e;
  e.battery_wh = s.battery_wh;
  e.hotel_w = s.hotel_w.value_or(0.0);
  e.k = s.k.value_or(0.0);
  e.table = s.k ? std::vector<std::pair<double, double>>{} : s.table;
  if (!e.in_range(spec.speed)) {
    throw InputError(spec.source, "$.energy.propulsion.table",
                     fmt::format("vehicle speed {} m/s is outside the table's speeds [{}, {}]",
                                 spec.speed, e.table.front().first, e.table.back().first));
  }
  if (!(e.hotel_w + e.propulsion_w(spec.speed) > 0.0)) {
    throw InputError(spec.source, "$.energy",
                     "hotel plus propulsion power must be > 0 at the vehicle speed");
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

Environment build_environment(const MissionSpec& spec) {
  Environment env;
  const EnvironmentSpec& s = spec.environment;
  if (spec.origin) env.frame.emplace(*spec.origin);
  if (s.currents) build_currents(spec, *s.currents, env);
  if (s.no_go_zones) build_zones(spec, *s.no_go_zones, env);
  if (s.bathymetry) build_bathymetry(spec, *s.bathymetry, env);
  if (s.energy) build_energy(spec, *s.energy, env);
  return env;
}

}  // namespace auvplan
