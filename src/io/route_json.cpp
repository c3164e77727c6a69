#include "auvplan/io/route_json.hpp"

#include <fmt/format.h>

#include <cmath>

#include "auvplan/io/files.hpp"
#include "auvplan/io/json_reader.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {

using nlohmann::json;

namespace {

// JSON has no infinity: an unknown bound is null.
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

NodeIndex lookup_id(const json& v, const Mission& mission, const std::string& source,
                    const std::string& path) {
  const std::string id = json_id(v, source, path);
  const NodeIndex i = mission.find(id);
  if (i < 0) {
    throw InputError(source, path,
                     fmt::format("waypoint \"{}\" is not in mission \"{}\"", id, mission.name()));
  }
  return i;
}

}  // namespace

json waypoint_id_json(const Mission& mission, NodeIndex i) {
  const auto& w = mission.waypoint(i);
  return id_json(w.id, w.numeric_id);
}

json route_to_json(const Mission& mission, const Route& route, const RouteMetrics& m) {
  json doc;
  doc["format"] = kRouteFormat;
  doc["mission"] = mission.name();
  json ids = json::array();
  for (const NodeIndex i : route.nodes) ids.push_back(waypoint_id_json(mission, i));
  doc["route"] = std::move(ids);
  json transit = json::array();
  for (std::size_t k = 0; k < route.legs(); ++k) {
    if (route.is_transit(k)) {
      transit.push_back({waypoint_id_json(mission, route.nodes[k]),
                         waypoint_id_json(mission, route.nodes[k + 1])});
    }
  }
  if (!transit.empty() || mission.allow_transit()) doc["transit_legs"] = std::move(transit);
  doc["metrics"] = {{"travel_time", finite_or_null(m.travel_time)},
                    {"time_available", mission.time_available()},
                    {"distance", finite_or_null(m.distance)},
                    {"weight", m.weight},
                    {"tasks", m.tasks},
                    {"priority_sum", m.priority_sum},
                    {"risk_sum", m.risk_sum},
                    {"violation", m.violation},
                    {"feasible", m.feasible},
                    {"cost", finite_or_null(m.cost)}};
  return doc;
}

json solve_result_to_json(const Mission& mission, const SolveResult& r, const RouteMetrics& m,
                          std::uint64_t seed) {
  json doc = route_to_json(mission, r.route, m);
  doc["planner"] = r.planner;
  doc["status"] = to_string(r.status);
  doc["seed"] = seed;
  doc["bound"] = finite_or_null(r.bound);
  if (std::isfinite(r.bound) && r.bound > 0.0) {
    doc["gap"] = std::max(0.0, (r.bound - m.weight) / r.bound);
  }
  doc["iterations"] = r.iterations;
  doc["cpu_seconds"] = r.seconds;
  doc["convergence"] = r.convergence;
  if (r.best_cost_route && !(*r.best_cost_route == r.route)) {
    json ids = json::array();
    for (const NodeIndex i : r.best_cost_route->nodes) ids.push_back(waypoint_id_json(mission, i));
    doc["best_cost_route"] = std::move(ids);
  }
  return doc;
}

Route route_from_json(const json& doc, const Mission& mission, const std::string& source) {
  const JsonObject root(doc, source, "$");
  // A route file carries many informative keys (planner, status, metrics...) that other
  // tools may extend, so unknown keys are allowed; but one within two edits of a key that
  // is read ("transit_leg") is a typo that would silently change the route's meaning.
  const std::string format = root.string("format");
  if (format != kRouteFormat) {
    root.fail("$.format", fmt::format("expected \"{}\", got \"{}\"", kRouteFormat, format));
  }
  for (const auto& item : doc.items()) {
    const std::string& key = item.key();
    if (key == "format" || key == "route" || key == "transit_legs" || key == "mission") continue;
    const std::string guess = closest_key(key, {"route", "transit_legs"});
    if (!guess.empty()) {
      root.fail("$." + key, "unknown key; did you mean \"" + guess + "\"?");
    }
  }
  const json& ids = root.array("route");
  Route route;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    route.nodes.push_back(lookup_id(ids[k], mission, source, fmt::format("$.route[{}]", k)));
  }
  if (root.has("transit_legs")) {
    const json& legs = root.array("transit_legs");
    route.transit.assign(route.legs(), 0);
    for (std::size_t t = 0; t < legs.size(); ++t) {
      const std::string path = fmt::format("$.transit_legs[{}]", t);
      if (!legs[t].is_array() || legs[t].size() != 2) {
        throw InputError(source, path, "expected a [from, to] pair");
      }
      const NodeIndex a = lookup_id(legs[t][0], mission, source, path + "[0]");
      const NodeIndex b = lookup_id(legs[t][1], mission, source, path + "[1]");
      bool found = false;
      for (std::size_t k = 0; k < route.legs(); ++k) {
        if (route.nodes[k] == a && route.nodes[k + 1] == b) {
          route.transit[k] = 1;
          found = true;
        }
      }
      if (!found) throw InputError(source, path, "this leg is not in the route");
    }
    bool any = false;
    for (const auto f : route.transit) any = any || f != 0;
    if (!any) route.transit.clear();
  }
  return route;
}

Route read_route_json(const std::string& path, const Mission& mission) {
  return route_from_json(parse_json_text(read_text_file(path), path), mission, path);
}

void check_route_legs(const Route& route, const Mission& mission, const std::string& source) {
  for (std::size_t k = 1; k < route.nodes.size(); ++k) {
    const std::string why = unusable_leg(mission, route.nodes[k - 1], route.nodes[k]);
    if (!why.empty()) throw InputError(source, fmt::format("$.route[{}]", k), why);
  }
}

}  // namespace auvplan
