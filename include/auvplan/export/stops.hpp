#pragma once
// A route as the vehicle will fly it: one stop per waypoint visited, with its position in
// both frames, its arrival time and the task done on the way there. Every export format
// is written from this one table, so they all agree.

#include <optional>
#include <string>
#include <vector>

#include "auvplan/env/geodesy.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

struct RouteStop {
  std::size_t seq = 0;  ///< 0 for the start
  NodeIndex node = 0;
  std::string id;
  double x = 0.0;  ///< metres east of the origin
  double y = 0.0;  ///< metres north
  double depth = 0.0;
  std::optional<GeoPoint> geo;  ///< when the mission is on the globe
  double arrival = 0.0;         ///< seconds after the start
  double hold = 0.0;            ///< seconds spent here on the waypoint's task
  std::string task;             ///< tasks done on the leg into this stop and here ("" = none)
  double leg_weight = 0.0;      ///< w_ij collected on the leg into this stop
};

struct RouteStops {
  std::string mission;
  std::optional<GeoPoint> origin;
  double speed = 0.0;
  double time_available = 0.0;
  std::vector<RouteStop> stops;
};

/// Altitude relative to the sea surface for a depth (never -0, which exports would print).
inline double altitude_of(double depth) noexcept { return depth == 0.0 ? 0.0 : -depth; }

/// The stop table of `route`; lat/lon are filled in when the mission has an origin.
/// InputError when a leg is not a usable edge of the mission (no edge, or +infinity
/// transit time): exports are for vehicles, which must never get such a leg.
RouteStops route_stops(const Mission& mission, const Route& route);

/// InputError (naming the mission file and "$.origin") unless the stops have lat/lon;
/// `format` names the export in the message.
void require_geographic(const Mission& mission, const RouteStops& stops, const std::string& format);

}  // namespace auvplan
