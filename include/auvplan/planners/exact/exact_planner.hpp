#pragma once
// The exact planner (`--planner exact`): branch-and-cut on COIN-OR CBC over CLP that proves
// the optimum or reports the best route with a bound. Formulation, cuts, statuses and
// parameters: docs/planner-exact.md.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "auvplan/planners/params.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

/// Parameters of the exact planner (`--param key=value`).
struct ExactParams {
  bool warm_start = true;         ///< warm_start: start from the `auto` heuristic's route
  double warm_start_time = -1.0;  ///< warm_start_time: heuristic's seconds (< 0: automatic)
  bool heuristics = false;        ///< heuristics: also CBC's own primal heuristics (guarded)
  std::int64_t strong =
      -1;                ///< strong: strong-branching candidates (-1: 0, then 10 after escalation)
  double gap = 0.0;      ///< gap: stop at this relative gap (0: prove optimality)
  std::int64_t log = 0;  ///< log: CBC log level (0-3), stderr
  bool best_first = true;     ///< best_first: open nodes by best bound (else CBC's default)
  bool rc_fixing = true;      ///< rc_fixing: fix columns by root reduced costs
  bool blossom = true;        ///< blossom: 2-matching (blossom) inequalities
  bool blossom_exact = true;  ///< blossom_exact: exact (Gomory-Hu) blossoms at the root
  std::int64_t trust = 10;    ///< trust: CBC's strong branchings before trusting pseudo-costs
  std::int64_t passes = 50;   ///< passes: cut passes per tree node
  bool warm_incumbent =
      true;  ///< warm_incumbent: the warm route is CBC's incumbent (else a cutoff)
  std::int64_t y_first =
      -1;  ///< y_first: 1 branch on waypoints before travel, 0 not, -1 until escalation
  std::int64_t escalate =
      500;  ///< escalate: nodes before the strong-branching search (strong, y_first -1)
  std::int64_t blossom_exact_tree =
      2;  ///< blossom_exact_tree: tree-node passes with exact blossoms
  /// purge_from: root rounds after which the slack cuts leave the LP every 10 rounds
  std::int64_t purge_from = 100;
  /// dense_purge: rows above which the root loop on the dense LP drops its slack cuts after
  /// each round (0: never)
  std::int64_t dense_purge = 300;
  /// own_tree: the planner's own branch-and-bound (own_tree.cpp: one LP re-solve a node,
  /// lazy cuts, no strong branching) instead of CBC's tree, for small models such as tour
  /// merging's unions. "Own tree" names that search only, and tour merging's `own_tree` key
  /// means the same; "CBC's tree" is the other; `dense_lp` is the LP solver either may use.
  bool own_tree = false;
  /// dense_lp: small LPs on the dense dual simplex (dense_lp.hpp): the own tree's node LPs
  /// when the root LP has at most 150 rows (else, or when it fails, CLP), and the root's cut
  /// loop as `dense_root` says
  bool dense_lp = true;
  /// dense_root: the root's cut loop on the dense dual simplex (with dense_lp); -1: with
  /// the own tree only (tour merging's unions); CBC's trees then start from CLP's own root
  /// (OPLib pr76-gen4-70 proven in 29 s against 70 s from the dense loop's, the same G1 and
  /// G2 medians; docs/planner-exact.md, "Dense root loop"); 0: never; 1: always
  std::int64_t dense_root = -1;
  /// core: the root LP starts on every waypoint's `core` most profitable edges and the warm
  /// start's (the others join by pricing, docs/planner-exact.md); 0: on every edge; -1:
  /// kAutoCoreEdges a waypoint on missions of more than kAutoCoreFrom edges, else every edge
  std::int64_t core = -1;
  /// blossoms_with_gsecs: root cut rounds after which a round that finds GSECs also
  /// separates blossoms (docs/planner-exact.md, "Separation"); -1: 30 with the own tree
  /// (tour merging's long root loops), never with CBC's; 0 and up: that many rounds
  std::int64_t blossoms_with_gsecs = -1;
};

/// The exact planner's declared parameters (docs/parameters.md).
const ParamTable<ExactParams>& exact_param_table();
/// Reads ExactParams; InputError for unknown keys or out-of-range values.
ExactParams parse_exact_params(const PlannerParams& params);
/// "exact" for the registry.
std::unique_ptr<Planner> make_exact_planner(const PlannerParams& params);

/// What a caller that knows the mission's structure (tour merging) may ask of one solve
/// beyond SolveOptions.
struct ExactRequest {
  /// The edges the root LP starts from (with the warm start's); the others join by pricing,
  /// so the result is still the whole mission's (tour merging's unions,
  /// docs/planner-exact.md). Empty: ExactParams::core decides.
  std::vector<EdgeIndex> core_edges;
  /// With core_edges: only the edges that would raise the root LP join it, and the search,
  /// its status and its bound are those of the mission with the core and them alone (a
  /// union and the legs it lacks that the LP sees, docs/planner-auto.md).
  bool core_only = false;
  /// Called once, when the root's cut loop ends; a better route it returns becomes the
  /// incumbent before root fixing (tour merging runs the search on the cores the root loop
  /// leaves idle).
  std::function<std::optional<Route>()> root_incumbent;
};

class ExactPlanner final : public Planner {
 public:
  explicit ExactPlanner(ExactParams params) : params_(params) {}
  std::string_view name() const noexcept override { return "exact"; }
  /// Statuses: Optimal (bound == weight), Feasible (stopped with a gap; result.bound is the
  /// best bound), Infeasible (proven: no route fits), Timeout (stopped with no route).
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override {
    return solve(mission, stop, options, ExactRequest{});
  }
  SolveResult solve(const Mission& mission, const StopCondition& stop, const SolveOptions& options,
                    const ExactRequest& request);

 private:
  ExactParams params_;
};

}  // namespace auvplan
