#pragma once
// Replacement in place: one waypoint (or, with run moves, two consecutive ones) gives way to
// one unvisited waypoint, or on sparse graphs to a path of two or three.

#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Replacement {
  /// The best replacement found so far (p < 0: none).
  struct Best {
    int p = -1;
    int len = 1;
    NodeIndex ks[3] = {-1, -1, -1};
    int count = 1;
    Delta d;
    double best_saving = -kTimeEps;  ///< the quickest equal-weight replacement's dt
  };

  /// The `len` nodes at positions p.. replaced by the `count` unvisited nodes ks, in order.
  static Delta evaluate(const LegTable& t, const SearchRoute& r, int p, int len,
                        const NodeIndex* ks, int count, double slack) noexcept {
    return run_delta(t, r, p, len, ks, count, slack);
  }
  static void apply(SearchRoute& r, const Best& b) {
    r.replace_run(b.p, b.len, {b.ks, static_cast<std::size_t>(b.count)}, b.d.modes.data());
  }
  /// The replacement that fits and gains most weight, above best_gain (raised to it); without
  /// a gain, one of equal weight that saves time (unit scores: a nearer waypoint for a
  /// farther one), which frees time for the next insertion. Candidates come from
  /// SearchState::free (the unvisited, non-tabu waypoints in increasing order).
  static void search(SearchState& s, const SearchRoute& r, double slack, double& best_gain,
                     Best& best);

 private:
  static void consider(Best& best, double& best_gain, int p, int len, const NodeIndex* ks,
                       int count, const Delta& d);
  /// Sparse graphs: one or two waypoints replaced by a path of two or three free ones.
  static void search_paths(SearchState& s, const SearchRoute& r, double slack, double& best_gain,
                           Best& best);
};

}  // namespace auvplan::search
