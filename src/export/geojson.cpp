// GeoJSON (RFC 7946): one LineString for the route, one Point per stop. Positions are
// [lon, lat, elevation] with elevation = -depth (RFC 7946 3.1.1: height above the
// ellipsoid; the sea surface is taken as 0).
#include <nlohmann/json.hpp>

#include "auvplan/export/export.hpp"
#include "auvplan/export/stops.hpp"

namespace auvplan {

std::string export_geojson(const Mission& mission, const Route& route) {
  using nlohmann::json;
  const RouteStops rs = route_stops(mission, route);
  require_geographic(mission, rs, "geojson");
  json line = json::array();
  json features = json::array();
  for (const auto& s : rs.stops) {
    const json position = {s.geo->lon, s.geo->lat, altitude_of(s.depth)};
    line.push_back(position);
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", position}}},
                        {"properties",
                         {{"seq", s.seq},
                          {"id", s.id},
                          {"depth_m", s.depth},
                          {"x_m", s.x},
                          {"y_m", s.y},
                          {"arrival_s", s.arrival},
                          {"hold_s", s.hold},
                          {"task", s.task},
                          {"leg_weight", s.leg_weight}}}});
  }
  const double duration = rs.stops.empty() ? 0.0 : rs.stops.back().arrival + rs.stops.back().hold;
  features.insert(features.begin(),
                  json{{"type", "Feature"},
                       {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                       {"properties",
                        {{"name", "route"},
                         {"mission", rs.mission},
                         {"speed_mps", rs.speed},
                         {"time_available_s", rs.time_available},
                         {"travel_time_s", duration}}}});
  const json doc = {{"type", "FeatureCollection"}, {"features", features}};
  return doc.dump(2) + "\n";
}

}  // namespace auvplan
