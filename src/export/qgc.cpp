// QGroundControl mission files for ArduSub: the .plan JSON and the plain "QGC WPL 110"
// text. Every stop is a MAV_CMD_NAV_WAYPOINT (16) in MAV_FRAME_GLOBAL_RELATIVE_ALT (3)
// with altitude = -depth (metres relative to home, the surface); param1 is the hold time
// (the waypoint's task duration). Home is the start waypoint at the surface.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "auvplan/export/export.hpp"
#include "auvplan/export/stops.hpp"

namespace auvplan {
namespace {

constexpr int kNavWaypoint = 16;        // MAV_CMD_NAV_WAYPOINT
constexpr int kFrameGlobal = 0;         // MAV_FRAME_GLOBAL (home row of WPL)
constexpr int kFrameRelativeAlt = 3;    // MAV_FRAME_GLOBAL_RELATIVE_ALT
constexpr int kAutopilotArdupilot = 3;  // MAV_AUTOPILOT_ARDUPILOTMEGA
constexpr int kVehicleSubmarine = 12;   // MAV_TYPE_SUBMARINE

}  // namespace

std::string export_qgc_plan(const Mission& mission, const Route& route) {
  using nlohmann::json;
  const RouteStops rs = route_stops(mission, route);
  require_geographic(mission, rs, "qgc-plan");
  json items = json::array();
  for (const auto& s : rs.stops) {
    const double alt = altitude_of(s.depth);
    items.push_back({{"AMSLAltAboveTerrain", nullptr},
                     {"Altitude", alt},
                     {"AltitudeMode", 1},
                     {"autoContinue", true},
                     {"command", kNavWaypoint},
                     {"doJumpId", s.seq + 1},
                     {"frame", kFrameRelativeAlt},
                     // hold, acceptance radius, pass radius, yaw (NaN = keep: null in JSON)
                     {"params", {s.hold, 0, 0, nullptr, s.geo->lat, s.geo->lon, alt}},
                     {"type", "SimpleItem"}});
  }
  const GeoPoint home = rs.stops.empty() ? *rs.origin : *rs.stops.front().geo;
  const json doc = {
      {"fileType", "Plan"},
      {"geoFence", {{"circles", json::array()}, {"polygons", json::array()}, {"version", 2}}},
      {"groundStation", "QGroundControl"},
      {"mission",
       {{"cruiseSpeed", rs.speed},
        {"firmwareType", kAutopilotArdupilot},
        {"globalPlanAltitudeMode", 1},
        {"hoverSpeed", rs.speed},
        {"items", items},
        {"plannedHomePosition", {home.lat, home.lon, 0}},
        {"vehicleType", kVehicleSubmarine},
        {"version", 2}}},
      {"rallyPoints", {{"points", json::array()}, {"version", 2}}},
      {"version", 1}};
  return doc.dump(4) + "\n";
}

std::string export_qgc_wpl(const Mission& mission, const Route& route) {
  const RouteStops rs = route_stops(mission, route);
  require_geographic(mission, rs, "qgc-wpl");
  // INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE, tab separated;
  // row 0 is home.
  std::string out = "QGC WPL 110\n";
  const GeoPoint home = rs.stops.empty() ? *rs.origin : *rs.stops.front().geo;
  out += fmt::format("0\t1\t{}\t{}\t0\t0\t0\t0\t{:.8f}\t{:.8f}\t0.000000\t1\n", kFrameGlobal,
                     kNavWaypoint, home.lat, home.lon);
  for (const auto& s : rs.stops) {
    out += fmt::format("{}\t0\t{}\t{}\t{:.6f}\t0\t0\t0\t{:.8f}\t{:.8f}\t{:.6f}\t1\n", s.seq + 1,
                       kFrameRelativeAlt, kNavWaypoint, s.hold, s.geo->lat, s.geo->lon,
                       altitude_of(s.depth));
  }
  return out;
}

}  // namespace auvplan
