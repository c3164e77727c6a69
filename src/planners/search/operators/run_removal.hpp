#pragma once
// Removal of two consecutive waypoints whose outer neighbours share a heavier edge (run
// moves, on with edge profits: two waypoints joined by a heavy edge often come and go
// together).

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct RunRemoval {
  /// The waypoints at positions q and q+1 go.
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int q, double slack) noexcept {
    return run_delta(t, r, q, 2, nullptr, 0, slack);
  }
  static void apply(SearchRoute& r, int q, const Delta& d) {
    r.replace_run(q, 2, {}, d.modes.data());
  }
  /// The runs p, p+1 and p-1, p.
  static bool improve_at(SearchState& s, SearchRoute& r, int p);
};

}  // namespace auvplan::search
