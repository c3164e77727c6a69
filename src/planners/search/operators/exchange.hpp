#pragma once
// Exchange: the best single improvement among an insertion (or a leg's task done) paid for
// by a removal (or a leg's task given up) elsewhere, and a waypoint replaced in place
// (replacement.hpp); with unit scores and no gain anywhere, a pair that keeps the weight
// and saves time. A route left over time is repaired.

#include "planners/search/operators/exchange_op.hpp"
#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Exchange {
  /// One improving exchange, applied; `have_spend`: ops.spend already holds the route's
  /// best insertions and SearchState::free its unvisited, non-tabu waypoints.
  static bool run(SearchState& s, SearchRoute& r, ExchangeOps& ops, bool have_spend);
  /// Whether the two halves touch a common leg (they cannot then be applied together).
  static bool conflict(const ExchangeOp& spend, const ExchangeOp& free);
  /// Applies spend and (when not null) free, the later part of the route first.
  static void apply(SearchState& s, SearchRoute& r, const ExchangeOp& spend,
                    const ExchangeOp* free);

 private:
  /// The moves that save time, by falling weight (then position, then time).
  static void collect_free_moves(const SearchState& s, const SearchRoute& r, ExchangeOps& ops);
  /// The moves that gain weight: every free waypoint's best insertion by weight and by time
  /// (unless have_spend), path insertions on sparse graphs, legs' tasks done.
  static void collect_spend_moves(SearchState& s, const SearchRoute& r, ExchangeOps& ops,
                                  bool have_spend);
  /// Sparse graphs: every insertion of a path of two or three free waypoints
  /// a -> k1 -> k2 (-> k3) -> b into a leg a -> b that gains weight, into ops.spend.
  static void add_path_spends(SearchState& s, const SearchRoute& r, ExchangeOps& ops);
};

}  // namespace auvplan::search
