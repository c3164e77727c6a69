#pragma once
// The local search of the iterated local search: moves that shorten the route (2-opt,
// Or-opt, swap, removal of worthless waypoints), that add waypoints by ratio insertion, that
// exchange visited for unvisited waypoints (and, with transit allowed, task legs for transit
// legs), a repair step for routes over time, and the perturbations. Each move is an operator
// of its own (operators/*.hpp) over the state they share (search_state.hpp); every move is
// evaluated in O(1) (moves.hpp) and the lists of candidates come from the neighbour lists
// on large graphs.

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/neighbours.hpp"
#include "planners/search/operators/exchange_op.hpp"
#include "planners/search/operators/insertion.hpp"
#include "planners/search/search_route.hpp"
#include "planners/search/search_state.hpp"

namespace auvplan::search {

class LocalSearch {
 public:
  /// `neighbours` guide insertions, `reorder` the 2-opt, Or-opt and swap moves.
  LocalSearch(const LegTable& table, const NeighbourLists& neighbours,
              const NeighbourLists& reorder, LocalSearchParams params);

  /// Applies improving moves until none is left: shorten, add, exchange.
  void optimise(SearchRoute& r);
  /// 2-opt, Or-opt, swaps and removals that gain weight or keep it and save time (with the
  /// exchange rate: gain dw - rate * dt), searched from the waypoints marked as changed,
  /// until none is left.
  bool shorten(SearchRoute& r);
  /// Marks every waypoint of r for the next shorten() (a route that is not a local optimum).
  void mark_all(const SearchRoute& r) { s_.mark_all(r); }
  /// Ratio insertion: the unvisited waypoint with the highest weight per added time that
  /// fits, at its best position, until nothing fits.
  bool add(SearchRoute& r);
  /// One improving exchange: an insertion (or a leg's task done) paid for by a removal (or
  /// a leg's task given up), or a waypoint replaced in place.
  bool exchange(SearchRoute& r);
  /// Drops the waypoints (or task legs) losing least weight per time saved until the route
  /// fits; false when it cannot be made to fit that way.
  bool repair(SearchRoute& r);
  /// Random segment removal, random drops, a double bridge, a spatial ruin, or a random
  /// waypoint forced in. The waypoints removed are barred from re-insertion until
  /// release_tabu(), so that the next optimise() has to look elsewhere instead of
  /// rebuilding the same route.
  void perturb(SearchRoute& r, Rng& rng);
  void release_tabu() noexcept { ++s_.stamp; }
  /// Forces a random unvisited waypoint in at its quickest position (possibly over time),
  /// pinned until release_tabu(); false when none could be placed in a few draws.
  bool force_random(SearchRoute& r, Rng& rng);
  /// Ratio insertion ranks by ratio * (1 + noise * u), u uniform in [0, 1) from `rng`
  /// (nullptr or noise 0: exact ranking).
  void set_noise(Rng* rng, double noise) noexcept {
    s_.noise_rng = rng;
    s_.noise = noise;
  }
  /// The searches check this clock (time limit, cancel flag) and end early, with a
  /// feasible route, when it says stop; nullptr: no clock.
  void set_clock(const StopCondition* stop) noexcept { s_.clock = stop; }
  /// The clock said stop (checked at most every few moves).
  bool out_of_time() const noexcept { return s_.timed_out; }

 private:
  /// The reordering and removal operators from position p, the first that improves.
  bool moves_from(SearchRoute& r, int p);
  /// A closed tour of three legs cannot lose a waypoint: a fresh random triangle.
  bool restart_small(SearchRoute& r, Rng& rng);

  SearchState s_;
  RatioInsertion insertion_;
  ExchangeOps ops_;
  std::uint32_t moves_ = 0;
  SearchRoute input_;  ///< optimise()'s input, returned if the search ended below it
  SearchRoute scratch_route_;
};

}  // namespace auvplan::search
