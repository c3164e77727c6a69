#pragma once
// A route: the sequence of waypoint indices the vehicle visits, start first, destination
// last, and which legs it only transits (allow_transit missions).

#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"

namespace auvplan {

struct Route {
  std::vector<NodeIndex> nodes;
  /// One flag per leg (nodes.size() - 1) or empty: 1 = travelled without doing its task.
  std::vector<std::uint8_t> transit;

  bool is_transit(std::size_t leg) const noexcept {
    return leg < transit.size() && transit[leg] != 0;
  }
  std::size_t legs() const noexcept { return nodes.empty() ? 0 : nodes.size() - 1; }
  bool operator==(const Route&) const = default;
};

/// Why the leg `from` -> `to` cannot be flown in `mission`, naming the leg and the mission
/// (its file): it is not an edge (never there, or removed by the environment step), or its
/// transit time is +infinity (a current it cannot make good). Empty when it can be flown.
/// Exports and plots refuse such legs: they are for vehicles.
std::string unusable_leg(const Mission& mission, NodeIndex from, NodeIndex to);

}  // namespace auvplan
