#pragma once
// A route: the sequence of waypoint indices the vehicle visits, start first, destination
// last, and which legs it only transits (allow_transit missions).

#include <cstdint>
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

}  // namespace auvplan
