#pragma once
// Swap: two waypoints exchange their positions.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Swap {
  /// The waypoints at positions p < q (both interior) exchanged.
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int p, int q,
                        double slack) noexcept {
    return swap_delta(t, r, p, q, slack);
  }
  static void apply(SearchRoute& r, int p, int q, const Delta& d) { r.swap(p, q, d.modes.data()); }
  /// The waypoint at p with those next to its reordering neighbours.
  static bool improve_at(SearchState& s, SearchRoute& r, int p);
};

}  // namespace auvplan::search
