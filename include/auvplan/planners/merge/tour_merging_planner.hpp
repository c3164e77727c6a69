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

// The figures behind each constant and key, with the commands that reproduce them:
// docs/planner-auto.md.

/// Missions of more waypoints are never merged automatically: the starts' first local
/// searches would use up their share of the time.
inline constexpr std::size_t kMaxAutoMergeWaypoints = 300;

/// The least time a start gets, per edge of the mission (G1's 1197 edges: 4.8 ms, about ten
/// first local searches); with less, fewer starts, and below two no merge: on such budgets
/// the ILS alone does better.
inline constexpr double kStartSecondsPerEdge = 4e-6;

/// The time a start is given when the budget allows, per edge, within `start_share` to
/// kMaxStartShare of the budget for all starts: short starts leave the merges more time,
/// which finds more optima than longer starts do.
inline constexpr double kStartWantedSecondsPerEdge = 4.5e-6;
inline constexpr double kMaxStartShare = 0.5;

/// The most of the time left after the starts that the merge takes, so that the search
/// after it always has some; a merge's tree often finds the optimum late, hence close to 1.
inline constexpr double kMergeShareOfRest = 0.97;

/// Automatic `price`: the merges are priced on the mission (the whole mission from the
/// union) when the merge has at least this long per edge of the mission, else on the union
/// (only the edges that raise its root LP join). A merge priced on the mission that ends
/// proves the mission's optimum, but it searches more edges than its union; on a short
/// budget the union's merges and their widening find more optima.
inline constexpr double kPricedMergeSecondsPerEdge = 9e-5;

/// The automatic `first_widen` with the merges' own tree on two or more threads: a tree on
/// two threads proves a somewhat wider first union in the time, and 3 edges a waypoint found
/// the most optima of the widths measured.
inline constexpr int kFirstWiden = 3;

/// Tour merging's keys (--param key=value); every other key is the ILS's (IlsParams).
struct TourMergingParams {
  /// "merge" [-1, 1]: 1 on, 0 off (the ILS alone); -1: on for missions with profits on
  /// edges (the paper's), at most kMaxAutoMergeWaypoints waypoints, no warm start, a time
  /// budget (a time limit, or no limit at all: then `default_time`) and no iteration limit.
  int merge = -1;
  int starts = 4;  ///< "starts" [2, 64]: independent ILS runs before the merge
  /// "start_share" [0.01, 0.9], or -1: the least share of the budget the starts take; -1:
  /// 0.2 when the merges' tree runs on two or more threads (a faster tree profits from more
  /// of the time), else 0.3
  double start_share = -1.0;
  /// The share the starts take on `threads` threads (start_share, or its automatic value).
  double starts_share(int threads) const {
    if (start_share >= 0.0) return start_share;
    return shared_tree && threads >= 2 ? 0.2 : 0.3;
  }
  double merge_share = 0.9;  ///< "merge_share" [0.01, 1]: the most of the budget the merge takes
  /// "widen" [0, 100000]: once a merge proves its union's optimum within its time, the
  /// union widened by every waypoint's `widen` most profitable edges is merged from that
  /// optimum, then by twice as many, ... (0: no widening). When the widened union is the
  /// whole mission, that proof is the mission's: the result is Optimal.
  int widen = 5;
  /// "own_tree" [0, 1]: the merges' branch-and-cut tree: 1 the exact planner's own tree
  /// (ExactParams::own_tree: one LP solve a node, dense LPs on small unions), 0 CBC's
  bool own_tree = true;
  /// "shared_tree" [0, 1]: 1: with two or more threads, the merges' own tree runs on all of
  /// them (workers sharing its open nodes, which finds more optima than a second chain);
  /// 0: one thread a tree (and `side` decides on a second chain).
  bool shared_tree = true;
  /// "side" [0, 1]: with `shared_tree` 0 and two or more threads, 1: a second chain of merges
  /// runs on another thread beside the first, from the union widened by `widen` edges a
  /// waypoint (the unions that lack the optimum mostly lack such edges); 0: one chain.
  bool side = true;
  /// "first_widen" [-1, 100000]: the first merge's union widened by this many edges a
  /// waypoint; -1: kFirstWiden (at most `widen`) when the merges' tree runs on two or more
  /// threads, else 0.
  int first_widen = -1;
  /// "root_search" [0, 1]: 1: with the merges' tree on two or more threads, the ILS searches
  /// the union on another thread while a merge's root loop runs on one, from the chain's
  /// best route; its route is the tree's incumbent when better; 0: the other cores wait.
  bool root_search = true;
  /// "price" [-1, 2]: every merge runs the exact planner on the whole mission with its
  /// root LP started on the union, the edges outside priced at the root; 1: every edge that
  /// may be in a better route joins, so a merge that ends proves the mission's optimum; 2:
  /// only those that would raise the root LP join, and the search is over the union and
  /// them (a union often lacks a leg or two of the optimum, and its LP asks for them); 0:
  /// every merge on its union alone; -1: 1 when the merge has kPricedMergeSecondsPerEdge per
  /// edge, else 2.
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
