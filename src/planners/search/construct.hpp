#pragma once
// Starting routes: the quickest route that exists (start -> destination, or the quickest
// simple cycle through the start of a closed tour), and the salvage of a warm-start route.

#include <cstdint>
#include <optional>
#include <vector>

#include "auvplan/model/route.hpp"
#include "planners/search/leg_table.hpp"

namespace auvplan::search {

struct StartRoute {
  std::vector<NodeIndex> nodes;     ///< empty: no route exists at all
  std::vector<std::uint8_t> modes;  ///< one per leg
  double time = kInfinity;          ///< total time of `nodes`
  /// No route is quicker than this one (so if it does not fit, the mission is infeasible).
  bool quickest = false;
};

/// For a path: [start, destination] when that leg fits, else the quickest path (Dijkstra
/// with waypoint task times). For a closed tour: the quickest triangle through the start
/// when one fits, else the quickest simple cycle (a Dijkstra per neighbour of the start).
StartRoute quickest_route(const Mission& mission, const LegTable& table);

/// The usable part of a previous plan: waypoints kept in order while the legs between them
/// exist, start and destination restored; nullopt when nothing usable is left. Transit
/// flags are kept where the mission allows them. May be over time (repair it).
std::optional<StartRoute> salvage(const Mission& mission, const LegTable& table,
                                  const Route& previous);

}  // namespace auvplan::search
