#pragma once
// What every move of the local search shares: the mission's tables and candidate lists, the
// parameters, the don't-look bits, the tabu and pinned marks of the last perturbation, the
// exchange rate of the reordering moves and the clock. The operators (operators/*.hpp)
// read and update it; LocalSearch owns it.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/moves.hpp"
#include "planners/search/neighbours.hpp"
#include "planners/search/search_route.hpp"

namespace auvplan::search {

/// Mode choice of a repair or an exchange's free move: the quickest combination.
inline constexpr double kNoSlack = -kInfinity;

struct SearchState {
  /// `neighbours` guide insertions, `reorder` the 2-opt, Or-opt and swap moves.
  SearchState(const LegTable& table, const NeighbourLists& neighbours,
              const NeighbourLists& reorder, LocalSearchParams p);

  const LegTable& t;
  const NeighbourLists& nb;
  const NeighbourLists& rb;
  LocalSearchParams params;

  /// Reordering moves accept dw - rate * dt > 0 (rate 0: lexicographic improvement).
  bool reorders(const Delta& d, double slack) const noexcept {
    if (rate <= 0.0) return improves(d, slack);
    return d.ok && d.dt <= slack && d.dw - rate * d.dt > kWeightEps;
  }
  /// Forced in by the last perturbation: kept on the route until release_tabu().
  bool pinned(NodeIndex k) const noexcept { return pins[static_cast<std::size_t>(k)] == stamp; }
  bool tabu(NodeIndex k) const noexcept { return tabus[static_cast<std::size_t>(k)] == stamp; }
  void pin(NodeIndex k) noexcept { pins[static_cast<std::size_t>(k)] = stamp; }
  void make_tabu(NodeIndex k) noexcept { tabus[static_cast<std::size_t>(k)] = stamp; }

  void mark(NodeIndex v) noexcept { dirty[static_cast<std::size_t>(v)] = 1; }
  /// Marks the waypoints at positions p-1..p+1.
  void mark_at(const SearchRoute& r, int p) noexcept {
    for (int q = std::max(0, p - 1); q <= std::min(r.legs(), p + 1); ++q) mark(r.node(q));
  }
  void mark_all(const SearchRoute& r) noexcept {
    for (int p = 0; p <= r.legs(); ++p) mark(r.node(p));
  }

  /// Checks the clock (every call: callers ration it); remembers a stop.
  bool time_up() noexcept {
    if (clock != nullptr && !timed_out && clock->interrupted()) timed_out = true;
    return timed_out;
  }

  /// Positions of v: one, or two for a closed tour's start (0 and legs()).
  int positions(const SearchRoute& r, NodeIndex v, int out[2]) const noexcept {
    const int q = r.position(v);
    if (q < 0) return 0;
    out[0] = q;
    if (q == 0 && t.closed_tour()) {
      out[1] = r.legs();
      return 2;
    }
    return 1;
  }
  /// Calls f(p) for the legs p where inserting k is worth evaluating.
  template <typename F>
  void for_each_insert_leg(const SearchRoute& r, NodeIndex k, F&& f) const {
    const int m = r.legs();
    if (nb.full()) {
      for (int p = 0; p < m; ++p) f(p);
      return;
    }
    int qs[2];
    for (const NodeIndex j : nb.of(k)) {
      const int count = positions(r, j, qs);
      for (int c = 0; c < count; ++c) {
        const int q = qs[c];
        if (q >= 1) f(q - 1);
        if (q <= m - 1) f(q);
      }
    }
  }
  /// free = the unvisited, non-tabu waypoints in increasing order.
  void collect_free(const SearchRoute& r);
  /// The length (2..longest) of the shortest run of unpinned waypoints from position p
  /// whose outer neighbours are joined by a usable leg, 0 if none.
  int bypass_run(const SearchRoute& r, int p, int longest) const;

  std::vector<std::uint32_t> tabus;
  std::vector<std::uint32_t> pins;
  std::vector<std::uint8_t> dirty;  ///< don't-look bits: 1 = search from this waypoint
  std::uint32_t stamp = 1;          ///< tabu and pinned marks equal to it are current
  double rate = 0.0;                ///< weight per time of the reordering moves' test
  const StopCondition* clock = nullptr;
  bool timed_out = false;
  Rng* noise_rng = nullptr;
  double noise = 0.0;
  std::vector<NodeIndex> free;  ///< unvisited, non-tabu waypoints (add, exchange)
  /// Longest path insertion searched: 0 (none), 2 or 3 waypoints, by the graph's mean
  /// degree (candidate lists are then whole, short adjacency lists); free_mark flags
  /// free's waypoints meanwhile.
  int path_insertions = 0;
  std::vector<std::uint8_t> free_mark;
  /// Unit scores (OPLib gen1): exchange() also takes an equal-weight exchange that saves
  /// time. With other scores it traps some runs (OPLib pr226-gen2 seed 2: 6027 of 6662).
  bool equal_scores = false;
};

}  // namespace auvplan::search
