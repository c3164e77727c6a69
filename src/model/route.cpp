#include "auvplan/model/route.hpp"

#include <fmt/format.h>

#include <cmath>

namespace auvplan {

std::string unusable_leg(const Mission& mission, NodeIndex from, NodeIndex to) {
  const bool edge = mission.has_edge(from, to);
  if (edge && std::isfinite(mission.transit_time(from, to))) return {};
  const std::string& source = mission.spec().source;
  const std::string name = source.empty() ? fmt::format("\"{}\"", mission.name()) : source;
  const std::string leg =
      fmt::format("leg \"{}\"-\"{}\"", mission.waypoint(from).id, mission.waypoint(to).id);
  if (!edge) {
    return fmt::format(
        "{} is not an edge of mission {} (never there, or removed by a no-go zone or the "
        "bathymetry)",
        leg, name);
  }
  return fmt::format("{} is unusable in mission {}: it cannot be made good against the current",
                     leg, name);
}

}  // namespace auvplan
