// MOOS-IvP helm behaviour file (.bhv) fragment: one BHV_Waypoint over the route's points
// in local x,y metres of the mission origin (the .moos LatOrigin/LongOrigin), and one
// BHV_ConstantDepth per leg, active while the waypoint behaviour heads for that leg's
// end point (WPT_INDEX, which BHV_Waypoint posts).
#include <fmt/format.h>

#include "auvplan/export/export.hpp"
#include "auvplan/export/stops.hpp"

namespace auvplan {

std::string export_moos(const Mission& mission, const Route& route) {
  const RouteStops rs = route_stops(mission, route);
  require_geographic(mission, rs, "moos");
  std::string out;
  out +=
      fmt::format("// auvplan route for mission \"{}\": {} points\n", rs.mission, rs.stops.size());
  out += "// Points are metres east (x) / north (y) of the mission origin; the .moos file\n";
  out += "// must use the same origin:\n";
  out += fmt::format("//   LatOrigin  = {:.8f}\n//   LongOrigin = {:.8f}\n", rs.origin->lat,
                     rs.origin->lon);
  out += "// Depth: one BHV_ConstantDepth per point k, active while BHV_Waypoint heads for\n";
  out += "// point k (WPT_INDEX = k); it holds that point's depth.\n\n";
  std::string points;
  for (const auto& s : rs.stops) {
    points += fmt::format("{}{:.2f},{:.2f}", s.seq == 0 ? "" : ":", s.x, s.y);
  }
  out += "Behavior = BHV_Waypoint\n{\n";
  out += "  name           = auvplan_route\n";
  out += "  pwt            = 100\n";
  out += "  condition      = DEPLOY = true\n";
  out += "  endflag        = RETURN = true\n";
  out += "  wpt_index_var  = WPT_INDEX\n";
  out += fmt::format("  speed          = {}\n", rs.speed);
  out += "  capture_radius = 5\n";
  out += "  slip_radius    = 15\n";
  out += "  lead           = 8\n";
  out += fmt::format("  points         = {}\n", points);
  out += "}\n";
  for (const auto& s : rs.stops) {
    out += "\nBehavior = BHV_ConstantDepth\n{\n";
    out += fmt::format("  name      = auvplan_depth_{}\n", s.seq);
    out += "  pwt       = 100\n";
    out += "  condition = DEPLOY = true\n";
    out += fmt::format("  condition = WPT_INDEX = {}\n", s.seq);
    out += "  duration  = no-time-limit\n";
    out += fmt::format("  depth     = {:.2f}\n", s.depth);
    out += fmt::format("  // waypoint {}{}\n", s.id, s.task.empty() ? "" : ", task " + s.task);
    out += "}\n";
  }
  return out;
}

}  // namespace auvplan
