#pragma once
// Removal of one waypoint that gains weight (possible with edge profits: w(a,b) can exceed
// w(a,u) + w(u,b)) or keeps it and saves time.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Removal {
  /// The waypoint at position p goes (1 <= p < legs()).
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int p, double slack) noexcept {
    return remove_delta(t, r, p, slack);
  }
  static void apply(SearchRoute& r, int p, const Delta& d) { r.remove(p, d.modes[0]); }
  static bool improve_at(SearchState& s, SearchRoute& r, int p);
};

}  // namespace auvplan::search
