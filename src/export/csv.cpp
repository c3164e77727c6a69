// CSV (RFC 4180): one row per stop. lat/lon stay empty when the mission has no origin.
#include <fmt/format.h>

#include "auvplan/export/export.hpp"
#include "auvplan/export/stops.hpp"

namespace auvplan {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string export_csv(const Mission& mission, const Route& route) {
  const RouteStops rs = route_stops(mission, route);
  std::string out = "seq,id,lat,lon,depth_m,x_m,y_m,arrival_s,hold_s,task\n";
  for (const auto& s : rs.stops) {
    const std::string lat = s.geo ? fmt::format("{:.8f}", s.geo->lat) : "";
    const std::string lon = s.geo ? fmt::format("{:.8f}", s.geo->lon) : "";
    out +=
        fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{}\n", s.seq, csv_field(s.id),
                    lat, lon, s.depth, s.x, s.y, s.arrival, s.hold, csv_field(s.task));
  }
  return out;
}

}  // namespace auvplan
