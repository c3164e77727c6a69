#pragma once
// The local search's moves, one operator per file (in the manner of PyVRP's search
// operators). An operator is a struct of static functions, called directly (no virtual
// call: the shorten loop runs them millions of times a second):
//
//   static Delta evaluate(const LegTable&, const SearchRoute&, <the move's positions>,
//                         double slack);   // the change in time and weight, O(1)
//   static void apply(SearchRoute&, <the move's positions>, const Delta&);  // performs it
//   static bool improve_at(SearchState&, SearchRoute&, int p);
//       // the first move from position p the search accepts, applied, its waypoints
//       // marked for the next pass (reordering and removal moves)
//
// The route-level ones (ratio insertion, exchange, replacement, repair, the perturbations)
// search the whole route at once and keep what they need between calls in their own
// state. Every evaluate() equals the change measured after apply() (tests/planners/search/
// operators_*_test.cpp).

#include "planners/search/moves.hpp"
#include "planners/search/search_state.hpp"
