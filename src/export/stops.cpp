#include "auvplan/export/stops.hpp"

#include <fmt/format.h>

#include "auvplan/model/errors.hpp"

namespace auvplan {

RouteStops route_stops(const Mission& mission, const Route& route) {
  RouteStops out;
  out.mission = mission.name();
  out.speed = mission.speed();
  out.time_available = mission.time_available();
  std::optional<LocalFrame> frame;
  if (mission.spec().origin) {
    out.origin = mission.spec().origin;
    frame.emplace(*out.origin);
  }
  double t = 0.0;
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const NodeIndex i = route.nodes[k];
    const WaypointSpec& w = mission.waypoint(i);
    RouteStop s;
    s.seq = k;
    s.node = i;
    s.id = w.id;
    s.x = w.x;
    s.y = w.y;
    s.depth = w.z;
    if (frame) s.geo = waypoint_geo(w, *frame);
    std::vector<std::string> tasks;
    if (k > 0) {
      const NodeIndex h = route.nodes[k - 1];
      const EdgeIndex e = mission.edge_index(h, i);
      // A vehicle must never be handed a leg the environment step ruled out. (A route read
      // from a file is checked first, naming the file: check_route_legs.)
      if (const std::string why = unusable_leg(mission, h, i); !why.empty()) {
        throw InputError(fmt::format("route position {}: {}", k, why));
      }
      const bool does_task = e != kNoEdge && mission.edge(e).has_task && !route.is_transit(k - 1);
      t += does_task ? mission.leg_time(h, i) : mission.transit_time(h, i);
      if (does_task) {
        const auto& task = mission.edge(e).task;
        tasks.push_back(task.id.empty() ? fmt::format("{}-{}", mission.waypoint(h).id, w.id)
                                        : task.id);
        s.leg_weight = mission.edge(e).weight;
      }
    }
    s.arrival = t;
    // Like evaluate(): a closed tour's return to the start does its task only once.
    const bool closing = k + 1 == route.nodes.size() && k > 0 && i == route.nodes.front();
    if (w.task && !closing) {
      s.hold = w.task->duration;
      tasks.push_back(w.task->id.empty() ? "at " + w.id : w.task->id);
    }
    t += s.hold;
    for (std::size_t n = 0; n < tasks.size(); ++n) s.task += (n == 0 ? "" : "; ") + tasks[n];
    out.stops.push_back(std::move(s));
  }
  return out;
}

void require_geographic(const Mission& mission, const RouteStops& stops,
                        const std::string& format) {
  if (!stops.origin) {
    throw InputError(mission.spec().source, "$.origin",
                     fmt::format("the {} export needs the mission on the globe: give an origin "
                                 "{{\"lat\": .., \"lon\": ..}} (or lat/lon waypoints)",
                                 format));
  }
}

}  // namespace auvplan
