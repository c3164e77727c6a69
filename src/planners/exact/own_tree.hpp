#pragma once
// The exact planner's own branch-and-cut tree on the root LP, for small models (tour merging's
// unions): one LP re-solve a node, warm from whatever basis the LP holds, lazy cuts at every node,
// the LP rounding as its heuristic, no strong branching. CBC spends 1.5-2 ms a node on a G1 union
// (about six LP solves: strong branching, cut passes, heuristics); this tree spends one
// solve and the separation. docs/planner-exact.md.

#include <cstdint>

#include "search_state.hpp"

namespace auvplan::exact {

struct OwnTreeOutcome {
  bool finished = false;     ///< every open node was searched or pruned (not stopped)
  double bound = kInfinity;  ///< bound on the weight of any route of the model
  std::int64_t nodes = 0;
  bool dense = false;          ///< the node LPs ran on DenseLp (else on CLP)
  std::int64_t fallbacks = 0;  ///< DenseLp solves that failed and were re-solved by CLP
};

/// Searches from the LP in `solver` (the root LP, its cuts, fixings and the core columns
/// of `state`) until every node is pruned by `state.best_weight + step` or the stop
/// condition ends it. Better routes go to `state.best`. `y_first`: branch on waypoints
/// before travel columns. `dense`: node LPs on DenseLp (dense_lp.hpp), else on CLP.
/// `threads` > 1: as many workers share the open nodes, each on its own copy of the LP
/// (the node order, and so the route among equals, then depends on timing).
OwnTreeOutcome own_tree_search(OsiClpSolverInterface& solver, SearchState& state, double step,
                               bool y_first, bool dense, int threads = 1);

}  // namespace auvplan::exact
