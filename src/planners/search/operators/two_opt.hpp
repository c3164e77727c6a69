#pragma once
// 2-opt: a part of the route reversed.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct TwoOpt {
  /// Positions i+1..j reversed (0 <= i, i+2 <= j <= legs()-1).
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int i, int j,
                        double slack) noexcept {
    return two_opt_delta(t, r, i, j, slack);
  }
  static void apply(SearchRoute& r, int i, int j, const Delta& d) {
    r.reverse(i, j, d.modes[0], d.modes[1]);
  }
  /// The legs leaving and entering position p against the legs of the reordering lists.
  static bool improve_at(SearchState& s, SearchRoute& r, int p);
};

}  // namespace auvplan::search
