#include "auvplan/env/prepare.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unordered_map>

#include "auvplan/env/environment.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

// True when some sample along p -> q passes closer than min_altitude to the seafloor (or
// over land). Samples outside the grid are counted in `outside` and not held against it.
bool too_shallow(const LocalPoint& p, const LocalPoint& q, const Bathymetry& b,
                 const LocalFrame& frame, std::size_t& outside) {
  const double d = std::hypot(q.x - p.x, q.y - p.y);
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(d / b.step)));
  bool any_outside = false;
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(n);
    const LocalPoint x{p.x + s * (q.x - p.x), p.y + s * (q.y - p.y), p.z + s * (q.z - p.z)};
    const GeoPoint g = frame.to_geo(x);
    const double elevation = b.grid.sample(g.lat, g.lon, 0.0);
    if (std::isnan(elevation)) {
      any_outside = true;
      continue;
    }
    if (x.z + b.min_altitude > -elevation) return true;
  }
  if (any_outside) ++outside;
  return false;
}

}  // namespace

EnvironmentReport prepare_environment(MissionSpec& spec) {
  EnvironmentReport report;
  std::size_t geo = 0;
  if (spec.origin) {
    const LocalFrame frame(*spec.origin);
    for (auto& w : spec.waypoints) {
      if (!w.geo) continue;
      const LocalPoint p = frame.to_local(*w.geo);
      w.x = p.x;
      w.y = p.y;
      w.z = p.z;
      ++geo;
    }
  }
  if (geo != 0) {
    report.notes.push_back(fmt::format(
        "geography: {} waypoints converted from lat/lon to the local east-north-down frame of "
        "origin ({:.6f}, {:.6f})",
        geo, spec.origin->lat, spec.origin->lon));
  }
  if (spec.environment.empty()) return report;
  if (spec.distance_matrix) {
    throw InputError(spec.source, std::string("$.") + spec.environment.first_section(),
                     "environment sections need a geometric mission (x/y or lat/lon waypoints)");
  }

  Environment env = build_environment(spec);
  for (auto& n : env.notes) report.notes.push_back(std::move(n));

  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) index.emplace(spec.waypoints[i].id, i);
  auto point = [&](const std::string& id) -> const WaypointSpec* {
    const auto it = index.find(id);
    return it == index.end() ? nullptr : &spec.waypoints[it->second];
  };
  auto local = [](const WaypointSpec& w) { return LocalPoint{w.x, w.y, w.z}; };

  if (!env.zones.empty() || env.bathymetry) {
    std::vector<std::size_t> by_zone(env.zones.size(), 0);
    std::size_t by_seafloor = 0;
    std::size_t outside = 0;
    std::vector<EdgeSpec> kept;
    kept.reserve(spec.edges.size());
    for (auto& e : spec.edges) {
      const WaypointSpec* a = point(e.from);
      const WaypointSpec* b = point(e.to);
      bool removed = false;
      if (a != nullptr && b != nullptr) {  // unknown ids are the Mission's to report
        for (std::size_t z = 0; z < env.zones.size() && !removed; ++z) {
          if (segment_hits_zone(local(*a), local(*b), env.zones[z])) {
            ++by_zone[z];
            removed = true;
          }
        }
        if (!removed && env.bathymetry &&
            too_shallow(local(*a), local(*b), *env.bathymetry, *env.frame, outside)) {
          ++by_seafloor;
          removed = true;
        }
      }
      if (!removed) kept.push_back(std::move(e));
    }
    const std::size_t before = spec.edges.size();
    spec.edges = std::move(kept);
    for (std::size_t z = 0; z < env.zones.size(); ++z) {
      report.notes.push_back(
          fmt::format("no-go zone \"{}\": {} edges removed", env.zones[z].name, by_zone[z]));
    }
    if (env.bathymetry) {
      report.notes.push_back(fmt::format(
          "bathymetry: {} edges removed (closer than {} m to the seafloor or over land, {})",
          by_seafloor, env.bathymetry->min_altitude, env.bathymetry->file));
      if (outside != 0) {
        report.notes.push_back(fmt::format(
            "bathymetry: {} edges leave the grid in places; those parts were not checked",
            outside));
      }
    }
    report.notes.push_back(fmt::format("edges: {} of {} kept", spec.edges.size(), before));
    if (spec.edges.empty() && before != 0) {
      // Otherwise the mission's own check says "needs at least one edge" of a file that has some.
      throw InputError(spec.source, spec.edges_path,
                       fmt::format("all {} edges were removed ({} by no-go zones, {} by the "
                                   "bathymetry); no route is possible",
                                   before, before - by_seafloor, by_seafloor));
    }
  }

  if (env.current) {
    const std::size_t n = spec.waypoints.size();
    std::vector<double> times(n * n, std::numeric_limits<double>::infinity());
    std::size_t legs = 0;
    std::size_t unusable = 0;
    std::size_t outside = 0;
    for (const auto& e : spec.edges) {
      const auto ia = index.find(e.from);
      const auto ib = index.find(e.to);
      if (ia == index.end() || ib == index.end()) continue;
      const LocalPoint p = local(spec.waypoints[ia->second]);
      const LocalPoint q = local(spec.waypoints[ib->second]);
      if (!env.current->covers(p) || !env.current->covers(q)) ++outside;
      for (const auto& [i, j, from, to] :
           {std::tuple{ia->second, ib->second, p, q}, std::tuple{ib->second, ia->second, q, p}}) {
        const double t = leg_transit_time(from, to, spec.speed, *env.current, env.current_step);
        times[i * n + j] = t;
        ++legs;
        if (!std::isfinite(t)) ++unusable;
      }
    }
    spec.transit_time_matrix = std::move(times);
    report.notes.push_back(fmt::format(
        "currents: {}; transit times of {} directed legs integrated in {} m steps; {} cannot be "
        "made good against the current and are unusable",
        env.current_description, legs, env.current_step, unusable));
    if (outside != 0) {
      report.notes.push_back(fmt::format(
          "currents: {} edges have an end outside the current grid (still water assumed there)",
          outside));
    }
  }

  if (env.energy) {
    const double endurance = env.energy->endurance_s(spec.speed);
    const double power = env.energy->hotel_w + env.energy->propulsion_w(spec.speed);
    const double time = spec.time_available;
    spec.time_available = std::min(time, endurance);
    report.notes.push_back(fmt::format(
        "energy: {} Wh at {:.1f} W ({:.1f} W hotel + {:.1f} W propulsion at {} m/s) lasts {:.0f} "
        "s; "
        "time available {:.0f} s; the {} budget binds: {:.0f} s",
        env.energy->battery_wh, power, env.energy->hotel_w, env.energy->propulsion_w(spec.speed),
        spec.speed, endurance, time, endurance < time ? "energy" : "time", spec.time_available));
  }
  return report;
}

}  // namespace auvplan
