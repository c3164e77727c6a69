#pragma once
// The default planner, "auto": tour merging on top of the iterated local search (ILS).
// A few short independent ILS runs; the exact planner on the union of the edges their elite
// routes travel (a small, sparse mission whose optimum often beats every run); then the ILS
// again from the merged route for the time left. Where merging does not apply (see
// TourMergingParams::merge) "auto" is the ILS alone. See docs/planner-auto.md, "Tour merging".

#include <cstdint>
#include <memory>

#include "auvplan/planners/planner.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"

namespace auvplan::merge {

/// Missions of more waypoints are never merged automatically: the starts' first local
/// searches would use up their share of the time.
inline constexpr std::size_t kMaxAutoMergeWaypoints = 300;

/// The least time a start gets, per edge of the mission (G1's 1197 edges: 4.8 ms, about ten
/// first local searches; G2's 4886: 19.5 ms); with less, fewer starts (and below two, no
/// merge: G2 at 0.1 s, 2e-6 here, mean gap 1.40 % against 1.27 % for the ILS alone).
inline constexpr double kStartSecondsPerEdge = 4e-6;

/// The time a start is given when the budget allows, per edge, within `start_share` to
/// kMaxStartShare of the budget for all starts. Session 9 had 7.5 us (G2 at 0.3 s: 37 ms
/// starts, 35 / 100 optima against 25 with 22.5 ms). Since session 12 the search runs about
/// 40 % more iterations in the same CPU time (a cheap clock) and the merges may take more of
/// the budget, and shorter starts leave them more: G2 at 0.3 s 53 and 52 / 100 with 4.5 us
/// (22.5 ms, the least share) against 46 and 48 with 7.5 us (seeds 1-10, 11-20), 68 against
/// 63 with two threads; G1 at 0.1 s unchanged (231 against 234-236 / 300; 284 and 282 with
/// two threads).
inline constexpr double kStartWantedSecondsPerEdge = 4.5e-6;
inline constexpr double kMaxStartShare = 0.5;

/// The most of the time left after the starts that the merge takes, so that the search
/// after it always has some. Session 12 (after the CPU clock stopped costing the search a
/// third of its iterations): 0.9 with `merge_share` 0.9 against 0.7 and 0.5 gave G1 at
/// 0.1 s 236 and 234 / 300 optima against 222-227 and 224 (two sets of seeds), G2 at 0.3 s
/// 46 / 100 against 44-47 (session 9, when G2's merges mostly ended at this cap: 35 / 100
/// optima and a mean gap of 0.59 % with all that was left, 34 and 0.45 % with 0.7).
/// Session 17 (merges priced on their unions, whose trees find G2 mission 10's optimum
/// late): 0.97 against 0.9, back to back, G2 at 0.3 s missions 3, 6 and 10, seeds 1-60:
/// 163 / 180 against 151 (1.0: 78 against 79 / 90 for 0.97), the other G2 missions 69 /
/// 70 both, G1 at 0.1 s 299 / 300 against 300.
inline constexpr double kMergeShareOfRest = 0.97;

/// Automatic `price`: the merges are priced on the mission (the whole mission from the
/// union) when the merge has at least this long per edge of the mission, else on the union
/// (only the edges that raise its root LP join). A merge priced on the mission that ends
/// proves the mission's optimum, but it searches more edges than its union, and on a short
/// budget the union's merges and their widening find more optima (session 16, two threads,
/// against unions without pricing: G2
/// 0.3 s 91 and 87 / 100 unpriced against 81-86 priced, 0.5 s 38 against 26 / 40 on
/// missions 1, 3, 6 and 10; at 0.7 s 16 against 18 / 20 on missions 3 and 10, at 1 s 119
/// against 118 / 120 with 111 proofs against 60; G1 at 0.3 s 30 / 30 both, 30 proofs
/// against 23; G1 at 0.1 s 100 against 99 / 100). 90 us: G2's merges from 0.45 s, G1's
/// from 0.11 s.
inline constexpr double kPricedMergeSecondsPerEdge = 9e-5;

/// The automatic `first_widen` with the merges' tree on two or more threads. G2 at 0.3 s,
/// two threads, merges priced on their unions, missions 3, 6 and 10, back to back: 3: 130
/// / 150 optima against 108 with 5 (seeds 1-50; mission 10: 38 against 24 / 50), 4: 70
/// against 80 / 90 with 3 (seeds 21-50), 2: 64 against 76 / 90 (seeds 51-80); the other
/// missions (69 and 70 / 70) and G1 at 0.1 s (100 / 100 both) unchanged.
inline constexpr int kFirstWiden = 3;

/// Tour merging's keys (--param key=value); every other key is the ILS's (IlsParams).
struct TourMergingParams {
  /// "merge" [-1, 1]: 1 on, 0 off (the ILS alone); -1: on for missions with profits on
  /// edges (the paper's), at most kMaxAutoMergeWaypoints waypoints, no warm start, a time
  /// budget (a time limit, or no limit at all: then `default_time`) and no iteration limit.
  int merge = -1;
  int starts = 4;  ///< "starts" [2, 64]: independent ILS runs before the merge
  /// "start_share" [0.01, 0.9], or -1: the least share of the budget the starts take; -1:
  /// 0.2 when the merges' tree runs on two or more threads (G2 at 0.3 s: 143 / 200 optima
  /// against 124 with 0.3), else 0.3 (one thread: 42 / 100 against 30 with 0.2)
  double start_share = -1.0;
  /// The share the starts take on `threads` threads (start_share, or its automatic value).
  double starts_share(int threads) const {
    if (start_share >= 0.0) return start_share;
    return tree && threads >= 2 ? 0.2 : 0.3;
  }
  double merge_share = 0.9;  ///< "merge_share" [0.01, 1]: the most of the budget the merge takes
  /// "widen" [0, 100000]: once a merge proves its union's optimum within its time, the
  /// union widened by every waypoint's `widen` most profitable edges is merged from that
  /// optimum, then by twice as many, ... (0: no widening). When the widened union is the
  /// whole mission, that proof is the mission's: the result is Optimal.
  int widen = 5;
  /// "lean" [0, 1]: the merges' branch-and-cut tree: 1 the exact planner's lean tree (one LP
  /// solve a node, dense LPs on small unions), 0 CBC's
  bool lean = true;
  /// "tree" [0, 1]: 1: with two or more threads, the merges' lean tree runs on all of them
  /// (workers sharing the open nodes; G2 at 0.3 s, 2 threads: 142 / 200 optima against 120
  /// with `side`); 0: one thread a tree (and `side` decides on a second chain).
  bool tree = true;
  /// "side" [0, 1]: with `tree` 0 and two or more threads, 1: a second chain of merges runs
  /// on another thread beside the first, from the union widened by `widen` edges a waypoint
  /// (G2 at 0.3 s, 2 threads: 59 / 100 optima against 42 without); 0: one chain.
  bool side = true;
  /// "first_widen" [-1, 100000]: the first merge's union widened by this many edges a
  /// waypoint; -1: kFirstWiden (at most `widen`) when the merges' tree runs on two or more
  /// threads, else 0.
  int first_widen = -1;
  /// "root_search" [0, 1]: 1: with the merges' tree on two or more threads, the ILS searches
  /// the union on another thread while a merge's root loop runs on one, from the chain's
  /// best route; its route is the tree's incumbent when better (G2 at 0.3 s, 2 threads: mean
  /// gap 0.15 % against 0.27 %, 218 / 300 optima against 209); 0: the other cores wait.
  bool root_search = true;
  /// "price" [-1, 2]: every merge runs the exact planner on the whole mission with its
  /// root LP started on the union, the edges outside priced at the root; 1: every edge that
  /// may be in a better route joins, so a merge that ends proves the mission's optimum; 2:
  /// only those that would raise the root LP join, and the search is over the union and
  /// them (a union lacks a leg or two of the optimum that its LP asks for: G2 mission 3's
  /// unions lack one in 4 of 10 runs, and it is always among them); 0: every merge on its
  /// union alone; -1: 1 when the merge has kPricedMergeSecondsPerEdge per edge, else 2.
  int price = -1;
  search::IlsParams search;  ///< the ILS's own keys

  static TourMergingParams parse(const PlannerParams& params);
};

/// Tour merging's declared parameters, the search's included (docs/parameters.md).
const ParamTable<TourMergingParams>& tour_merging_param_table();

/// How the starts share a budget: `count` runs of `slice` seconds each. `count` is how many
/// starts of at least kStartSecondsPerEdge per edge `start_share` of the budget holds (at
/// most `starts`; below two there is no merge); each asks for kStartWantedSecondsPerEdge
/// per edge, within `start_share` to kMaxStartShare of the budget in all. `least_count`:
/// at least this many starts however short they are (merge=1 forces two). `threads`: the
/// run's (for the automatic start_share).
struct StartPlan {
  int count = 0;
  double slice = 0.0;
};
StartPlan plan_starts(std::size_t edges, double budget, const TourMergingParams& params,
                      int least_count = 0, int threads = 1);

class TourMergingPlanner final : public Planner {
 public:
  explicit TourMergingPlanner(TourMergingParams params) : params_(params), ils_(params.search) {}
  std::string_view name() const noexcept override { return "auto"; }
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override;

 private:
  bool merges(const Mission& mission, const StopCondition& stop, const SolveOptions& options) const;
  /// The time budget: the limit, or without one the ILS's own cap of a run.
  double budget(const StopCondition& stop) const;

  TourMergingParams params_;
  search::IteratedLocalSearch ils_;
};

}  // namespace auvplan::merge

namespace auvplan {
/// "auto" for the registry: tour merging over the iterated local search.
std::unique_ptr<Planner> make_tour_merging_planner(const PlannerParams& params);
}  // namespace auvplan
