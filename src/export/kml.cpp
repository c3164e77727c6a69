// KML 2.2 for Google Earth: the route as a LineString and one Placemark per stop, with
// altitude -depth in "absolute" mode (metres relative to sea level).
#include <fmt/format.h>

#include "auvplan/export/export.hpp"
#include "auvplan/export/stops.hpp"
#include "auvplan/export/xml.hpp"

namespace auvplan {

std::string export_kml(const Mission& mission, const Route& route) {
  const RouteStops rs = route_stops(mission, route);
  require_geographic(mission, rs, "kml");
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
  out += fmt::format("  <name>{}</name>\n", xml_escape(rs.mission));
  out +=
      "  <Style "
      "id=\"route\"><LineStyle><color>ff00a5ff</color><width>3</width></LineStyle></Style>\n";
  out += "  <Placemark>\n    <name>route</name>\n    <styleUrl>#route</styleUrl>\n";
  out += "    <LineString>\n      <altitudeMode>absolute</altitudeMode>\n      <coordinates>";
  for (const auto& s : rs.stops) {
    out += fmt::format("{}{:.8f},{:.8f},{:.3f}", s.seq == 0 ? "" : " ", s.geo->lon, s.geo->lat,
                       altitude_of(s.depth));
  }
  out += "</coordinates>\n    </LineString>\n  </Placemark>\n";
  for (const auto& s : rs.stops) {
    out += fmt::format("  <Placemark>\n    <name>{}</name>\n", xml_escape(s.id));
    out += fmt::format(
        "    <description>seq {}, depth {:.1f} m, arrival {:.0f} s{}</description>\n", s.seq,
        s.depth, s.arrival, s.task.empty() ? "" : xml_escape(", task " + s.task));
    out += "    <ExtendedData>\n";
    out += fmt::format("      <Data name=\"seq\"><value>{}</value></Data>\n", s.seq);
    out += fmt::format("      <Data name=\"depth_m\"><value>{}</value></Data>\n", s.depth);
    out += fmt::format("      <Data name=\"arrival_s\"><value>{}</value></Data>\n", s.arrival);
    out += fmt::format("      <Data name=\"task\"><value>{}</value></Data>\n", xml_escape(s.task));
    out += "    </ExtendedData>\n";
    out += fmt::format(
        "    <Point>\n      <altitudeMode>absolute</altitudeMode>\n      "
        "<coordinates>{:.8f},{:.8f},{:.3f}</coordinates>\n    </Point>\n  </Placemark>\n",
        s.geo->lon, s.geo->lat, altitude_of(s.depth));
  }
  out += "</Document>\n</kml>\n";
  return out;
}

}  // namespace auvplan
