#pragma once
// How quickly a route can reach each waypoint from the start and go on from it to the
// destination: the lower bounds behind "no route through i fits" (the exact planner's
// reduction, the local search's candidate waypoints).

#include <cstdint>
#include <vector>

#include "auvplan/model/mission.hpp"

namespace auvplan {

/// Dijkstra over the mission's legs, each travelled in its quicker way (transit when the
/// mission allows it, else doing the task). A path never re-enters its start or leaves its
/// destination; a tour never re-enters its start on the way out.
struct QuickestTimes {
  /// start -> i, the node times of the start and of every waypoint entered (i's included).
  std::vector<double> from_start;
  /// i -> destination, the node times of the waypoints after i (a tour's start: none).
  std::vector<double> to_destination;
  /// The waypoint before i on a quickest start -> i (-1: none).
  std::vector<NodeIndex> before;
  /// The waypoint after i on a quickest i -> destination (-1: none).
  std::vector<NodeIndex> after;

  /// Some route through i might fit `budget`: from_start + to_destination (the start and
  /// the destination always).
  bool may_visit(const Mission& m, NodeIndex i, double budget) const {
    if (i == m.start() || i == m.destination()) return true;
    const auto k = static_cast<std::size_t>(i);
    return from_start[k] + to_destination[k] <= budget;
  }
  /// Some route might travel i -> j taking `time` on the leg and fit `budget` (a path's
  /// legs never enter its start or leave its destination).
  bool may_travel(const Mission& m, NodeIndex i, NodeIndex j, double time, double budget) const;
};

/// `usable` (one flag an edge, optional): the quickest ways over those edges alone (a
/// branch-and-cut's core), infinite where they reach nothing.
QuickestTimes quickest_times(const Mission& mission,
                             const std::vector<std::uint8_t>* usable = nullptr);

}  // namespace auvplan
