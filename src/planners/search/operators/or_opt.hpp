#pragma once
// Or-opt: a segment of 1..or_opt_max waypoints moved elsewhere, optionally reversed.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct OrOpt {
  /// Positions i..e (1 <= i <= e <= legs()-1) moved between p and p+1, where p < i-1 or
  /// e < p <= legs()-1.
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int i, int e, int p, bool reversed,
                        double slack) noexcept {
    return or_opt_delta(t, r, i, e, p, reversed, slack);
  }
  static void apply(SearchRoute& r, int i, int e, int p, bool reversed, const Delta& d) {
    r.move_segment(i, e, p, reversed, d.modes.data());
  }
  /// Segments starting or ending at p, next to the reordering neighbours of their ends.
  static bool improve_at(SearchState& s, SearchRoute& r, int p);
};

}  // namespace auvplan::search
