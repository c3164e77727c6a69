#pragma once
// Repair of a route over time (warm starts, perturbations, exchanges paid for later): drops
// the waypoint or the task leg that loses least weight per time saved until the route fits.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Repair {
  /// False when the route cannot be made to fit that way.
  static bool run(SearchState& s, SearchRoute& r);
};

}  // namespace auvplan::search
