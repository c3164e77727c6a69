#include "auvplan/planners/exact/exact_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/profitable_edges.hpp"
#include "auvplan/planners/params.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"
#include "cbc_search.hpp"
#include "greedy.hpp"
#include "op_model.hpp"

namespace auvplan {
namespace {

constexpr double kOptimalityTolerance = 1e-6;
// The automatic core (ExactParams::core = -1): on large missions the root LP on 5 edges a
// waypoint, the rest priced in, proves sooner than on every edge; on small ones it makes no
// difference (docs/planner-exact.md, "Pricing").
constexpr int kAutoCoreEdges = 5;
constexpr std::size_t kAutoCoreFrom = 2000;

struct Candidate {
  Route route;
  double weight = -kInfinity;
  std::string source;
};

// Whether `route` became the best.
bool offer(const Mission& mission, const Route& route, const std::string& source, Candidate& best) {
  if (route.nodes.empty()) return false;
  const ValidationReport report = validate(mission, route);
  if (!report.ok() || report.weight <= best.weight) return false;
  best = {route, report.weight, source};
  return true;
}

// The best route as the model's 0/1 vector (empty when there is none or it cannot be
// encoded); the model's weight of it may exceed the route's (a free task done), and then
// becomes the best's weight.
std::vector<double> encode_best(const exact::OpModel& model, Candidate& best) {
  if (best.route.nodes.empty()) return {};
  std::vector<double> v = model.encode(best.route);
  if (!v.empty()) best.weight = std::max(best.weight, model.weight_of(v.data()));
  return v;
}

// The heuristic start: `auto` when this build has it, otherwise the greedy insertion.
void heuristic_start(const Mission& mission, const exact::OpModel& model, const StopCondition& stop,
                     const SolveOptions& options, const ExactParams& params, Candidate& best) {
  bool have_auto = false;
  if (params.warm_start) {
    try {
      auto planner = make_iterated_local_search({});
      StopCondition sub;
      // Automatic: 0.05 ms per edge, within [0.02, 0.5] s (twice as long made the proofs
      // slower: a better start saves less than the search costs).
      double limit =
          params.warm_start_time >= 0.0
              ? params.warm_start_time
              : std::clamp(5e-5 * static_cast<double>(mission.edges().size()), 0.02, 0.5);
      if (stop.has_time_limit()) limit = std::min(limit, 0.2 * std::max(0.0, stop.remaining()));
      sub.with_time_limit(limit);
      SolveOptions o = options;
      o.warm_start.reset();
      o.verbose = false;
      const SolveResult r = planner->solve(mission, sub, o);
      have_auto = true;
      if (r.found_feasible) offer(mission, r.route, "auto", best);
    } catch (const InputError&) {
      have_auto = false;  // `auto` not in this build: fall back to the greedy
    }
  }
  // The greedy only when nothing better is at hand: given a warm start (tour merging's best
  // route) it is seldom better, and on a whole G2 mission it costs ~20 ms.
  if (!have_auto && !options.warm_start) {
    offer(mission, exact::greedy_route(mission, model.shortest_route()), "greedy", best);
  }
}

// The model's columns of `edges` and of the route's legs, as run_cbc's start core (empty
// when `edges` is: every column).
std::vector<std::uint8_t> start_core(const Mission& mission, const exact::OpModel& model,
                                     const std::vector<EdgeIndex>& edges, const Route& route) {
  if (edges.empty()) return {};
  std::vector<std::uint8_t> wanted(mission.edges().size(), 0);
  for (const EdgeIndex e : edges) {
    if (e < 0 || static_cast<std::size_t>(e) >= wanted.size()) {
      throw InternalError(fmt::format("exact: core edge {} is not an edge of the mission", e));
    }
    wanted[static_cast<std::size_t>(e)] = 1;
  }
  for (std::size_t k = 0; k + 1 < route.nodes.size(); ++k) {
    const EdgeIndex e = mission.edge_index(route.nodes[k], route.nodes[k + 1]);
    if (e != kNoEdge) wanted[static_cast<std::size_t>(e)] = 1;
  }
  std::vector<std::uint8_t> core(model.columns().size(), 0);
  for (const exact::Pair& p : model.pairs()) {
    if (p.edge == kNoEdge || wanted[static_cast<std::size_t>(p.edge)] == 0) continue;
    for (const int c : p.travel) {
      if (c >= 0) core[static_cast<std::size_t>(c)] = 1;
    }
  }
  return core;
}

}  // namespace

const ParamTable<ExactParams>& exact_param_table() {
  using P = ExactParams;
  constexpr ParamLevel A = ParamLevel::Advanced;
  constexpr std::int64_t kLots = 1000000000;
  static const ParamTable<P> table =
      ParamTable<P>("exact")
          .boolean("warm_start", &P::warm_start, "start from the iterated local search's route")
          .real("warm_start_time", &P::warm_start_time, -1.0, 3600.0,
                "seconds of that search (< 0: automatic)")
          .real("gap", &P::gap, 0.0, 1.0, "stop at this relative gap (0: prove the optimum)")
          .integer("log", &P::log, 0, 3, "CBC's log level, on stderr")
          .boolean("heuristics", &P::heuristics, "CBC's own primal heuristics too (guarded)", A)
          .integer("strong", &P::strong, -1, 100,
                   "strong-branching candidates (-1: 0, then 10 after escalation)", A)
          .boolean("best_first", &P::best_first, "open nodes by best bound (else CBC's order)", A)
          .boolean("rc_fixing", &P::rc_fixing, "fix columns by the root's reduced costs", A)
          .boolean("blossom", &P::blossom, "2-matching (blossom) inequalities", A)
          .boolean("blossom_exact", &P::blossom_exact, "exact (Gomory-Hu) blossoms at the root", A)
          .integer("trust", &P::trust, 0, 1000,
                   "CBC's strong branchings before it trusts pseudo-costs", A)
          .integer("passes", &P::passes, 1, 1000, "cut passes a tree node", A)
          .boolean("warm_incumbent", &P::warm_incumbent,
                   "the warm route is CBC's incumbent (else only a cutoff)", A)
          .integer("y_first", &P::y_first, -1, 1,
                   "branch on waypoints before travel: 1 yes, 0 no, -1 until escalation", A)
          .integer("escalate", &P::escalate, 1, kLots, "nodes before the strong-branching search",
                   A)
          .integer("blossom_exact_tree", &P::blossom_exact_tree, 0, 1000,
                   "tree-node passes with exact blossoms", A)
          .integer("purge_from", &P::purge_from, 1, kLots,
                   "root rounds after which slack cuts leave the LP every 10 rounds", A)
          .integer("dense_purge", &P::dense_purge, 0, kLots,
                   "rows above which the dense root loop drops slack cuts each round (0: never)", A)
          .boolean("own_tree", &P::own_tree,
                   "the own branch-and-bound tree (one LP solve a node) instead of CBC's, for "
                   "small models",
                   A)
          .boolean("dense_lp", &P::dense_lp,
                   "the own tree's node LPs on the dense dual simplex (root LP <= 150 rows)", A)
          .integer("dense_root", &P::dense_root, -1, 1,
                   "the root's cut loop on the dense dual simplex: 1 always, 0 never, -1 with the "
                   "own tree",
                   A)
          .integer("core", &P::core, -1, 1000000,
                   "root LP on every waypoint's `core` most profitable edges, the rest priced in "
                   "(0: every edge; -1: automatic)",
                   A)
          .integer("blossoms_with_gsecs", &P::blossoms_with_gsecs, -1, kLots,
                   "root rounds after which a round with GSECs also separates blossoms (-1: "
                   "automatic)",
                   A);
  return table;
}

ExactParams parse_exact_params(const PlannerParams& params) {
  return exact_param_table().parse(params);
}

SolveResult ExactPlanner::solve(const Mission& mission, const StopCondition& stop,
                                const SolveOptions& options, const ExactRequest& request) {
  SolveResult result;
  result.planner = "exact";
  const exact::OpModel model(mission);
  if (model.trivially_infeasible()) {
    result.status = SolveStatus::Infeasible;
    result.bound = -kInfinity;
    result.seconds = stop.elapsed();
    return result;
  }

  Candidate best;
  if (options.warm_start) offer(mission, *options.warm_start, "warm start", best);
  offer(mission, model.shortest_route(), "shortest path", best);
  heuristic_start(mission, model, stop, options, params_, best);
  std::vector<double> warm = encode_best(model, best);
  std::vector<EdgeIndex> core_edges = request.core_edges;
  const std::int64_t per_waypoint =
      params_.core >= 0 ? params_.core
                        : (mission.edges().size() > kAutoCoreFrom ? kAutoCoreEdges : 0);
  if (core_edges.empty() && per_waypoint > 0 && mission.time_available() > 0.0) {
    core_edges = profitable_edges(mission, static_cast<int>(per_waypoint),
                                  std::max(0.0, best.weight) / mission.time_available());
  }
  if (options.verbose) {
    std::cerr << fmt::format(
        "exact: {} columns ({} edges kept of {}), {} rows, {} model; start {:.4f} ({})\n",
        model.columns().size(), model.pairs().size(), mission.edges().size(), model.rows().size(),
        model.directed() ? "directed" : "undirected", best.weight,
        best.source.empty() ? "none" : best.source);
  }

  // A route found beside the root loop (ExactRequest::root_incumbent) joins as the warm
  // start when it is better.
  std::function<void(std::vector<double>&, double&)> late_warm;
  if (request.root_incumbent) {
    late_warm = [&](std::vector<double>& vector, double& weight) {
      const std::optional<Route> route = request.root_incumbent();
      if (!route || !offer(mission, *route, "beside the root", best)) return;
      std::vector<double> v = encode_best(model, best);
      if (v.empty() || best.weight <= weight) return;
      vector = std::move(v);
      weight = best.weight;
    };
  }
  // The search on the core alone only for a core the caller gave.
  const bool core_only = request.core_only && !request.core_edges.empty();
  const exact::CbcOutcome out =
      exact::run_cbc(model, warm, best.weight, stop, params_, options.verbose, options.threads,
                     late_warm, start_core(mission, model, core_edges, best.route), core_only);
  if (!out.route.nodes.empty()) offer(mission, out.route, "branch-and-cut", best);

  result.iterations = out.nodes;
  result.seconds = stop.elapsed();
  result.found_feasible = !best.route.nodes.empty();
  if (result.found_feasible) result.route = best.route;
  if (!result.found_feasible) {
    result.status = out.finished ? SolveStatus::Infeasible : SolveStatus::Timeout;
    result.bound = out.finished ? -kInfinity : out.bound;
  } else {
    result.bound = std::max(best.weight, out.bound);
    const bool closed_gap =
        result.bound - best.weight <= kOptimalityTolerance * std::max(1.0, std::abs(best.weight));
    result.status = out.finished && closed_gap ? SolveStatus::Optimal : SolveStatus::Feasible;
    if (result.status == SolveStatus::Optimal) result.bound = best.weight;
  }
  if (options.verbose) {
    std::cerr << fmt::format(
        "exact: {} in {:.2f} s, weight {:.4f}, bound {:.4f}, {} nodes, {} cuts ({} blossoms), "
        "{} candidates rejected, LP {:.4f}, root {:.4f}, {} columns fixed at 0 and {} at 1 at "
        "the root, {} root cuts kept ({} non-zeros), root "
        "loop {} rounds to {:.2f} s{}{}{}{}\n",
        to_string(result.status), result.seconds, best.weight, result.bound, out.nodes, out.cuts,
        out.blossoms, out.rejected, out.lp_bound, out.root_bound, out.fixed, out.fixed_one,
        out.root_cuts_kept, out.root_cut_elements, out.root_rounds, out.root_seconds,
        out.escalated ? ", escalated to strong branching" : "",
        out.own_tree ? fmt::format(", own tree on {} LPs ({} fallbacks to CLP)",
                                   out.own_tree_dense ? "dense" : "CLP", out.dense_fallbacks)
                     : "",
        out.searched_again > 0
            ? fmt::format(", searched again {} times (a rejected candidate outweighed the best)",
                          out.searched_again)
            : "",
        core_edges.empty()
            ? std::string()
            : fmt::format(", root LP from {} core edges, {} edges priced in{}", core_edges.size(),
                          out.priced, core_only ? " (the search on them alone)" : ""));
  }
  return result;
}

std::unique_ptr<Planner> make_exact_planner(const PlannerParams& params) {
  return std::make_unique<ExactPlanner>(parse_exact_params(params));
}

}  // namespace auvplan
