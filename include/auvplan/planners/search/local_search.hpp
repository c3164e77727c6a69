#pragma once
// The local search of the auto planner: moves that shorten the route (2-opt, Or-opt,
// removal of worthless waypoints), that add waypoints by ratio insertion, that exchange
// visited for unvisited waypoints (and, with transit allowed, task legs for transit legs),
// a repair step for routes over time, and the perturbation of the iterated local search.
// Every move is evaluated in O(1) (moves.hpp) and the lists of candidates come from the
// neighbour lists on large graphs.

#include <cstdint>
#include <vector>

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/search/leg_table.hpp"
#include "auvplan/planners/search/moves.hpp"
#include "auvplan/planners/search/neighbours.hpp"
#include "auvplan/planners/search/search_route.hpp"
#include "auvplan/planners/stop_condition.hpp"

namespace auvplan::search {

struct LocalSearchParams {
  int or_opt_max = 3;             ///< longest segment Or-opt moves
  double perturb_fraction = 0.3;  ///< largest share of the route one perturbation removes
  int perturb_max = 12;           ///< and at most this many waypoints
  /// Reordering moves (2-opt, Or-opt, swap) accept dw - rate * dt > 0, rate being this
  /// factor times the route's weight per time: time saved is worth weight (0: lexicographic).
  double exchange_rate = 1.0;
  /// Perturbations include a spatial ruin (a waypoint and its nearest visited neighbours).
  bool spatial_ruin = true;
  /// Moves on runs of two waypoints: drop two consecutive ones, pay for an insertion with
  /// them, or put one in their place. With profits on edges two waypoints joined by a heavy
  /// edge often come and go together.
  bool run_moves = false;
};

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
  void mark_all(const SearchRoute& r);
  /// Ratio insertion: the unvisited waypoint with the highest weight per added time that
  /// fits, at its best position, until nothing fits.
  bool add(SearchRoute& r);
  /// One improving exchange: an insertion (or a leg's task done) paid for by a removal (or
  /// a leg's task given up), or a waypoint replaced in place.
  bool exchange(SearchRoute& r);
  /// Drops the waypoints (or task legs) losing least weight per time saved until the route
  /// fits; false when it cannot be made to fit that way.
  bool repair(SearchRoute& r);
  /// Random segment removal, random drops, a double bridge, or a random waypoint forced in. The
  /// waypoints removed are barred from re-insertion until release_tabu(), so that the next
  /// optimise() has to look elsewhere instead of rebuilding the same route.
  void perturb(SearchRoute& r, Rng& rng);
  void release_tabu() noexcept { ++stamp_; }
  /// Forces a random unvisited waypoint in at its quickest position (possibly over time),
  /// pinned until release_tabu(); false when none could be placed in a few draws.
  bool force_random(SearchRoute& r, Rng& rng);
  /// Ratio insertion ranks by ratio * (1 + noise * u), u uniform in [0, 1) from `rng`
  /// (nullptr or noise 0: exact ranking).
  void set_noise(Rng* rng, double noise) noexcept {
    noise_rng_ = rng;
    noise_ = noise;
  }
  /// The searches check this clock (time limit, cancel flag) and end early, with a
  /// feasible route, when it says stop; nullptr: no clock.
  void set_clock(const StopCondition* stop) noexcept { clock_ = stop; }
  /// The clock said stop (checked at most every few moves).
  bool out_of_time() const noexcept { return timed_out_; }

 private:
  struct Op {
    enum Kind : std::uint8_t { Insert, InsertPath, Remove, RemoveRun, Toggle } kind;
    int p;        ///< leg (Insert, Toggle) or first position (Remove, RemoveRun)
    NodeIndex k;  ///< inserted node (Insert; InsertPath: the first)
    double dt;
    double dw;
    std::uint8_t modes[4];
    NodeIndex k2 = -1;  ///< InsertPath: the second inserted node
    NodeIndex k3 = -1;  ///< InsertPath: the third (-1: a path of two)
  };

  /// Calls f(p) for the legs p where inserting k is worth evaluating.
  template <typename F>
  void for_each_insert_leg(const SearchRoute& r, NodeIndex k, F&& f) const;
  /// Positions of v: one, or two for a closed tour's start (0 and legs()).
  int positions(const SearchRoute& r, NodeIndex v, int out[2]) const;
  /// Inserts unvisited k together with one unvisited neighbour j at the quickest leg.
  bool insert_through(SearchRoute& r, NodeIndex k);
  bool restart_small(SearchRoute& r, Rng& rng);
  /// The length (2..longest) of the shortest run of unpinned waypoints from position p
  /// whose outer neighbours are joined by a usable leg, 0 if none.
  int bypass_run(const SearchRoute& r, int p, int longest) const;
  bool moves_from(SearchRoute& r, int p);
  bool removal_at(SearchRoute& r, int p);
  bool two_opt_at(SearchRoute& r, int p);
  bool swap_at(SearchRoute& r, int p);
  bool or_opt_at(SearchRoute& r, int p);
  void mark(NodeIndex v) noexcept { dirty_[static_cast<std::size_t>(v)] = 1; }
  /// Marks the waypoints at positions p-1..p+1.
  void mark_at(const SearchRoute& r, int p);
  static bool conflict(const Op& spend, const Op& free);
  /// add(); with `record`, its last scan (finding nothing) leaves exchange()'s insertions
  /// of the same route in spend_ops_ (spend_ready_).
  bool add_scan(SearchRoute& r, bool record);
  /// add() with transit allowed: the legs' modes depend on the slack, so every insertion
  /// scans all free waypoints again.
  bool add_with_modes(SearchRoute& r);
  /// Every leg in task mode: k's best insertions over all its legs (see add_scan).
  void scan_insertions(const SearchRoute& r, NodeIndex k, double slack);
  /// Compares inserting k into leg p with k's best insertions so far.
  void consider_insertion(const SearchRoute& r, NodeIndex k, int p, double slack);
  struct InsertBest;
  /// Keeps an insertion (dt, dw) into leg a -> b if it beats one of the three bests.
  static void note_insertion(InsertBest& fit, InsertBest& by_weight, InsertBest& by_time, double dt,
                             double dw, NodeIndex a, NodeIndex b, double slack);
  /// exchange(); `have_spend`: spend_ops_ already holds the route's best insertions and
  /// free_ its unvisited, non-tabu waypoints.
  bool exchange_from(SearchRoute& r, bool have_spend);
  /// free_ = the unvisited, non-tabu waypoints in increasing order.
  void collect_free(const SearchRoute& r);
  /// Keeps the best insertion of k by weight (ties: less time) and by time.
  static void note_spend(Op& by_weight, Op& by_time, double dt, double dw, int p, NodeIndex k,
                         std::uint8_t m1 = kTask, std::uint8_t m2 = kTask);
  void push_spend(const Op& by_weight, const Op& by_time);
  /// Sparse graphs: every insertion of a path of two or three free waypoints
  /// a -> k1 -> k2 (-> k3) -> b into a leg a -> b that gains weight, into spend_ops_.
  void add_path_spends(const SearchRoute& r);
  void apply_pair(SearchRoute& r, const Op& spend, const Op* free);

  const LegTable& t_;
  const NeighbourLists& nb_;
  const NeighbourLists& rb_;
  LocalSearchParams params_;
  bool reorders(const Delta& d, double slack) const noexcept {
    if (rate_ <= 0.0) return improves(d, slack);
    return d.ok && d.dt <= slack && d.dw - rate_ * d.dt > kWeightEps;
  }
  /// Forced in by the last perturbation: kept on the route until release_tabu().
  bool pinned(NodeIndex k) const noexcept { return pinned_[static_cast<std::size_t>(k)] == stamp_; }
  bool tabu(NodeIndex k) const noexcept { return tabu_[static_cast<std::size_t>(k)] == stamp_; }

  /// Checks the clock (every call: callers ration it); remembers a stop.
  bool time_up() noexcept {
    if (clock_ != nullptr && !timed_out_ && clock_->interrupted()) timed_out_ = true;
    return timed_out_;
  }
  SearchRoute scratch_route_;
  const StopCondition* clock_ = nullptr;
  bool timed_out_ = false;
  std::uint32_t moves_ = 0;
  SearchRoute input_;  ///< optimise()'s input, returned if the search ended below it
  std::vector<Op> free_ops_;
  std::vector<Op> spend_ops_;
  bool spend_ready_ = false;
  std::vector<NodeIndex> free_;  ///< unvisited, non-tabu waypoints (add, exchange)
  /// Longest path insertion searched: 0 (none), 2 or 3 waypoints, by the graph's mean
  /// degree (candidate lists are then whole, short adjacency lists); free_mark_ flags
  /// free_'s waypoints meanwhile.
  int path_insertions_ = 0;
  /// Unit scores (OPLib gen1): exchange() also takes an equal-weight exchange that saves
  /// time. With other scores it traps some runs (OPLib pr226-gen2 seed 2: 6027 of 6662).
  bool equal_scores_ = false;
  std::vector<std::uint8_t> free_mark_;
  /// A waypoint's best insertion: into the leg a -> b (a = -1: none), which stays the same
  /// leg, at whatever position, while other legs change.
  struct InsertBest {
    double ratio = 0.0;
    double dt = 0.0;
    double dw = 0.0;
    NodeIndex a = -1;
    NodeIndex b = -1;
  };
  std::vector<InsertBest> fits_;       ///< per waypoint: best ratio (no noise) that fits
  std::vector<InsertBest> by_weight_;  ///< per waypoint: most weight (ties: less time)
  std::vector<InsertBest> by_time_;    ///< per waypoint: least time
  std::vector<double> factor_;         ///< per waypoint: this add()'s noise factor
  /// add_scan() calls are numbered; a waypoint's bests are current when it was free in the
  /// previous call (seen_), and a leg is new when its start node was not followed by the
  /// same node in the previous call (next_at_scan_, next_scan_). A call cut short by the
  /// clock skips a number, so that nothing half-updated carries over.
  std::uint32_t scan_id_ = 1;
  std::vector<std::uint32_t> seen_;
  std::vector<NodeIndex> next_at_scan_;
  std::vector<std::uint32_t> next_scan_;
  std::vector<int> new_legs_;
  double last_slack_ = 0.0;
  std::vector<std::uint32_t> tabu_;
  std::vector<std::uint32_t> pinned_;
  std::vector<std::uint8_t> dirty_;
  std::uint32_t stamp_ = 1;
  Rng* noise_rng_ = nullptr;
  double noise_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace auvplan::search
