#pragma once
// A perturbation: a random unvisited waypoint forced in at its quickest position (possibly
// over time), pinned until the tabu is released, so that the repair makes room around it.

#include "auvplan/model/rng.hpp"
#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct ForceInsert {
  /// False when none could be placed in a few draws.
  static bool run(SearchState& s, SearchRoute& r, Rng& rng);

 private:
  /// Inserts unvisited k together with one unvisited neighbour j at the quickest leg.
  static bool insert_through(SearchState& s, SearchRoute& r, NodeIndex k);
};

}  // namespace auvplan::search
