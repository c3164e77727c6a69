#pragma once
// "ils": an iterated local search over routes with native edge and waypoint profits, the
// search that tour merging ("auto") runs and the exact planner's warm start. One search per thread,
// each with its own random stream; the best route wins, ties going to the lowest thread index. See
// docs/planner-auto.md.

#include <cstdint>
#include <memory>
#include <vector>

#include "auvplan/planners/params.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan::search {

/// The local search's own parameters (part of IlsParams).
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

/// Whether any edge carries a profit (the paper's missions), which sets several defaults.
bool has_edge_profits(const Mission& mission);

/// The planner's parameters (--param key=value), with their defaults and bounds.
struct IlsParams {
  int neighbours = 0;  ///< "neighbours" [0, 100000]: candidate list length, 0 = automatic
  /// "reorder_neighbours" [-1, 100000]: list length of 2-opt/Or-opt/swap, 0 = all,
  /// -1 = 5 with edge profits, else 16
  int reorder_neighbours = -1;
  LocalSearchParams search;  ///< "perturb", "rate" (see LocalSearchParams)
  int or_opt = -1;  ///< "or_opt" [-1, 8]: longest Or-opt segment, -1 = 2 with edge profits, else 3
  double noise = 0.2;     ///< "noise" [0, 10]: randomised ratio insertion after a perturbation
  double anchor = 1.0;    ///< "anchor" [0, 1]: share of fresh routes grown from a random waypoint
  int spatial_ruin = -1;  ///< "spatial_ruin" [-1, 1]: -1 = on without edge profits, else off
  int run_moves = -1;     ///< "run_moves" [-1, 1]: moves on two waypoints; -1 = with edge profits
  /// "fresh_noise" [-1, 10]: noise of the fresh pool routes (0: none; -1: 1 without edge
  /// profits, else none)
  double fresh_noise = -1.0;
  /// "accept" [-1, 1]: keep a worse route within this share; -1 = 0.01 with edge profits,
  /// else 0.1
  double accept = -1.0;
  std::int64_t pool = 8;   ///< "pool" [1, 1000]: elite routes each thread keeps
  double crossover = 0.3;  ///< "crossover" [0, 1]: share of iterations that recombine
  /// "warm_grow" [0, 2^40]: warm-started, the pool starts with the warm route alone and
  /// gains a member every this many iterations (0: filled at once, as cold)
  std::int64_t warm_grow = 20;
  std::int64_t restart = 150;  ///< "restart": idle iterations before the best re-enters the pool
  std::int64_t stall = 4000;   ///< "stall": idle iterations per thread that end a default run
  double default_time = 1.0;   ///< "default_time": seconds cap of a run given no limit
  /// "rank" [-1, 1]: reordering lists of the nearest legs (0) or of the most profitable
  /// (1: weight - time x the start route's weight per second); -1 = 1 with edge profits
  int rank = -1;

  static IlsParams parse(const PlannerParams& params);
};

/// The search's declared parameters (docs/parameters.md); tour merging includes them.
const ParamTable<IlsParams>& ils_param_table();

class IteratedLocalSearch final : public Planner {
 public:
  explicit IteratedLocalSearch(IlsParams params) : params_(params) {}
  std::string_view name() const noexcept override { return "ils"; }
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override;
  /// The same search; `elite` (when not null) receives every thread's elite pool at the end
  /// (feasible routes, the best among them), for tour merging (planners/merge).
  SolveResult solve(const Mission& mission, const StopCondition& stop, const SolveOptions& options,
                    std::vector<Route>* elite);

 private:
  IlsParams params_;
};

}  // namespace auvplan::search

namespace auvplan {
/// "ils" for the registry: the iterated local search alone (no tour merging).
std::unique_ptr<Planner> make_iterated_local_search(const PlannerParams& params);
}  // namespace auvplan
