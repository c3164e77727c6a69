#pragma once
// A perturbation: the double bridge A B C D -> A C B D on three random cut positions.

#include "auvplan/model/rng.hpp"
#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct DoubleBridge {
  /// Segments [p1, p2) and [p2, p3) exchanged (1 <= p1 < p2 < p3 <= legs()).
  static bool feasible(const LegTable& t, const SearchRoute& r, int p1, int p2, int p3) noexcept {
    return t.usable(r.node(p1 - 1), r.node(p2)) && t.usable(r.node(p3 - 1), r.node(p1)) &&
           t.usable(r.node(p2 - 1), r.node(p3));
  }
  static void apply(SearchRoute& r, int p1, int p2, int p3) { r.double_bridge(p1, p2, p3); }
  /// Three distinct cuts drawn from rng (a route of >= 8 legs); false, with the draws made
  /// and the route unchanged, when a new leg is missing.
  static bool run(SearchState& s, SearchRoute& r, Rng& rng);
};

}  // namespace auvplan::search
