#include "cbc_search.hpp"

// CbcModel.hpp first: the other CBC headers use its declarations without including it.
#include <CbcModel.hpp>
// clang-format off
#include <CbcCompareObjective.hpp>
#include <CbcCutGenerator.hpp>
#include <CbcEventHandler.hpp>
#include <CbcHeuristic.hpp>
#include <CbcHeuristicDiveCoefficient.hpp>
#include <CbcHeuristicFPump.hpp>
#include <CbcHeuristicLocal.hpp>
#include <CbcHeuristicRINS.hpp>
#include <CbcSimpleInteger.hpp>
#include <CglCutGenerator.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>
// clang-format on
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <tuple>

#include "auvplan/eval/validator.hpp"
#include "lp_rounding.hpp"
#include "own_tree.hpp"
#include "root_loop.hpp"
#include "search_state.hpp"
#include "separation.hpp"

namespace auvplan::exact {
namespace {

constexpr double kStepTolerance = 1e-4;
constexpr std::int64_t kHardStrong = 10;  // strong-branching candidates after escalation
constexpr int kLostSearches = 3;  // searches again after one that may have lost a better route
// The automatic blossoms_with_gsecs of the own tree: after 30 root rounds a round that finds
// GSECs separates blossoms too, which ends tour merging's long root loops in far fewer
// rounds at the same bound; from the first round it loses optima, and CBC's searches are
// faster with GSECs first (docs/planner-exact.md, "Separation").
constexpr std::int64_t kOwnTreeBlossomsWithGsecsAfter = 30;

// Whether every weight is an integer (then so is every route's weight).
bool integral_objective(const OpModel& model) {
  for (const Column& c : model.columns()) {
    if (std::abs(c.weight - std::round(c.weight)) > 1e-9 || std::abs(c.weight) > 1e9) return false;
  }
  return true;
}

class LazyCuts final : public CglCutGenerator {
 public:
  explicit LazyCuts(std::shared_ptr<SearchState> shared) : shared_(std::move(shared)) {}
  CglCutGenerator* clone() const override { return new LazyCuts(*this); }
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs,
                    const CglTreeInfo info = CglTreeInfo()) override {
    // A heuristic's sub-model has other columns: our cuts are written for the main one.
    if (si.getNumCols() != shared_->lp_columns()) return;
    auto& buf = shared_->buffer;
    buf.clear();
    // Exact blossoms in the tree only in a node's first passes (blossom_exact_tree): they
    // cost a Gomory-Hu tree a call, and the later passes mostly find GSECs again.
    shared_->separator.set_exact_blossoms(info.pass < shared_->exact_tree_passes);
    shared_->separator.separate(shared_->expand(si.getColSolution(), shared_->full), buf);
    for (SparseRow& r : buf) {
      shared_->to_lp(r);
      OsiRowCut cut;
      cut.setRow(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data());
      cut.setLb(std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo);
      cut.setUb(std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
      cut.setGloballyValid(true);
      cs.insert(cut);
    }
    shared_->cuts += static_cast<std::int64_t>(buf.size());
  }

 private:
  std::shared_ptr<SearchState> shared_;
};

class Guard final : public CbcEventHandler {
 public:
  explicit Guard(std::shared_ptr<SearchState> shared) : shared_(std::move(shared)) {}
  CbcEventHandler* clone() const override { return new Guard(*this); }
  CbcAction event(CbcEvent which) override {
    if (which == beforeSolution2) {
      // CBC's RINS / small-B&B heuristics run sub-models (fewer or presolved columns) that
      // clone this handler; their solutions reach the main model, and are judged, only
      // through its own beforeSolution2. Reading them against our columns would overrun.
      if (model_->parentModel() != nullptr || model_->getNumCols() != shared_->lp_columns()) {
        return noAction;
      }
      const double* lp = model_->bestSolution();
      if (lp == nullptr) return noAction;
      const double* x = shared_->expand(lp, full_);
      Route route = shared_->model->extract_route(x);
      const bool ok = !route.nodes.empty() && validate(shared_->model->mission(), route).ok();
      if (!ok) {
        ++shared_->rejected;
        shared_->killed_bound = std::max(shared_->killed_bound, shared_->model->weight_of(x));
        std::vector<SparseRow> cuts;
        shared_->separator.separate(x, cuts);
        for (SparseRow& r : cuts) shared_->lost_cuts.push_back(std::move(r));
        return killSolution;
      }
      const double w = shared_->model->weight_of(x);
      if (w > shared_->best_weight) {
        shared_->best_weight = w;
        shared_->best = std::move(route);
      }
      return noAction;
    }
    if (which == node || which == treeStatus) {
      // Iterations are branch-and-bound nodes; a target weight stops at the first route
      // that reaches it.
      if (shared_->stop->should_stop(shared_->node_offset + model_->getNodeCount(), 0,
                                     shared_->best_weight)) {
        return stop;
      }
    }
    return noAction;
  }

 private:
  std::shared_ptr<SearchState> shared_;
  std::vector<double> full_;
};

// Rounds the node's LP solution into a route: walk from the start along the largest
// travel values while the destination stays reachable in time, close the route by a
// shortest way, then insert nodes greedily with scores biased by their y values.
class LpRouteHeuristic final : public CbcHeuristic {
 public:
  // Made when the root is done: the core (the rounding's edges) stays as it is from then on.
  LpRouteHeuristic(CbcModel& cbc, std::shared_ptr<SearchState> shared)
      : CbcHeuristic(cbc),
        shared_(std::move(shared)),
        rounding_(*shared_->model, shared_->core_edges()) {
    setHeuristicName("lp-route");
  }
  CbcHeuristic* clone() const override { return new LpRouteHeuristic(*this); }
  void resetModel(CbcModel* cbc) override { model_ = cbc; }
  bool shouldHeurRun(int /*whereFrom*/) override { return true; }

  int solution(double& objective, double* new_solution) override {
    const std::int64_t interval = 1 + std::min<std::int64_t>(199, shared_->heuristic_fails / 10);
    if (++shared_->heuristic_ticks % interval != 0) return 0;
    const int found = round_lp(objective, new_solution);
    shared_->heuristic_fails = found != 0 ? 0 : shared_->heuristic_fails + 1;
    return found;
  }

 private:
  int round_lp(double& objective, double* new_solution) {
    const double* lp = model_->solver()->getColSolution();
    if (lp == nullptr || model_->solver()->getNumCols() != shared_->lp_columns()) return 0;
    const OpModel& om = *shared_->model;
    const Route route = rounding_.round(shared_->expand(lp, full_));
    if (route.nodes.empty()) return 0;
    const std::vector<double> v = om.encode(route);
    if (v.empty()) return 0;
    const double w = om.weight_of(v.data());
    if (-w >= objective - 1e-9) return 0;
    // A route through a column outside the core is no better than the incumbent.
    for (std::size_t c = 0; c < v.size(); ++c) {
      if (v[c] != 0.0 && shared_->to_core[c] < 0) return 0;
    }
    for (std::size_t k = 0; k < shared_->core.size(); ++k) {
      new_solution[k] = v[static_cast<std::size_t>(shared_->core[k])];
    }
    objective = -w;
    return 1;
  }

  std::shared_ptr<SearchState> shared_;
  LpRounding rounding_;  // on the core's edges
  std::vector<double> full_;
};

// One search of a tree from the root LP: whether it ended by itself (not by a limit), hit
// its node limit, and its bound on the weight.
struct Pass {
  bool finished = false;
  bool node_limit = false;
  double bound = kInfinity;
};

// The tree stage after the root: CBC's searches (the first, the escalated one, the searches
// again after a lost candidate, and the own tree to end a proof CBC keeps losing), or the own
// tree alone (params.own_tree). Counts into `out`.
class TreeStage {
 public:
  TreeStage(OsiClpSolverInterface& solver, std::shared_ptr<SearchState> shared,
            const ExactParams& params, const StopCondition& stop, bool verbose, int threads,
            double step, const std::vector<int>& fixed_one, CbcOutcome& out)
      : solver_(solver),
        shared_(std::move(shared)),
        params_(params),
        stop_(stop),
        verbose_(verbose),
        threads_(threads),
        step_(step),
        fixed_one_(fixed_one),
        out_(out) {}

  Pass run() {
    if (params_.own_tree) return own_tree_pass();
    // Escalation: first the search that suits narrow gaps (y-first, no strong branching:
    // the paper's G1/G2 and most of OPLib close within a few hundred nodes); when it reaches
    // `escalate` nodes (500), a fresh search with strong branching and without priorities
    // (pr76-gen4-70: ~22 s to the proof instead of ~100 s; see docs/planner-exact.md).
    const bool automatic = params_.strong < 0 && params_.y_first < 0;
    // Exact blossoms in the tree (blossom_exact_tree passes a node) only in the escalated or
    // the single explicit search: in the short first one they cost more than they save.
    const int tree_passes =
        params_.blossom_exact ? static_cast<int>(params_.blossom_exact_tree) : 0;
    shared_->exact_tree_passes = automatic ? 0 : tree_passes;
    Pass pass = cbc_search(false, automatic && !stop_.should_stop(0) ? params_.escalate : -1);
    if (automatic && pass.node_limit && !stop_.should_stop(0)) {
      out_.escalated = true;
      shared_->exact_tree_passes = tree_passes;
      learn_lost();
      pass = cbc_search(true, -1);
    }
    for (int again = 0;
         again < kLostSearches && pass.finished && lost_better() && !stop_.should_stop(0);
         ++again) {
      learn_lost();
      ++out_.searched_again;
      pass = cbc_search(out_.escalated, -1);
    }
    // CBC still losing a heavier candidate: the own tree, which cuts off an integral
    // non-route instead of fathoming its node, ends the proof (OPLib berlin52-gen4-60: three
    // searches again, each killing a 2090, left the bound at 2090; the optimum is 2089).
    if (pass.finished && lost_better() && !stop_.should_stop(0)) {
      learn_lost();
      pass = own_tree_pass();
    }
    return pass;
  }

  // A finished search that killed a candidate heavier than the best route may have lost the
  // better route with the killed node (OPLib berlin52-gen4-60 from a warm start of 2085:
  // "optimal" 2085, the optimum is 2089): it searches again, from the best route so far. A
  // search that still loses one, or is stopped, keeps the kill in its bound.
  bool lost_better() const { return shared_->killed_bound > shared_->best_weight + step_ + 1e-9; }

 private:
  // The killed candidates' cuts join the LP of the next search, which starts afresh.
  void learn_lost() {
    for (SparseRow& r : shared_->lost_cuts) shared_->to_lp(r);
    add_rows(solver_, shared_->lost_cuts);
    shared_->lost_cuts.clear();
    shared_->killed_bound = -kInfinity;
  }

  Pass own_tree_pass() {
    const OwnTreeOutcome tree =
        own_tree_search(solver_, *shared_, step_, params_.y_first != 0, params_.dense_lp, threads_);
    out_.nodes += tree.nodes;
    shared_->node_offset += tree.nodes;
    out_.own_tree = true;
    out_.own_tree_dense = tree.dense;
    out_.dense_fallbacks = tree.fallbacks;
    Pass p;
    p.finished = tree.finished;
    p.bound = tree.bound;
    return p;
  }

  // CBC's limits, branching and log for one search. `hard`: strong branching on 10
  // candidates and no y-first priorities.
  void configure(CbcModel& cbc, bool hard, std::int64_t node_limit) const {
    const int log = static_cast<int>(params_.log > 0 ? params_.log : (verbose_ ? 1 : 0));
    cbc.setLogLevel(log);
    cbc.messageHandler()->setLogLevel(log);
    cbc.solver()->messageHandler()->setLogLevel(0);
    cbc.setNumberThreads(0);
    cbc.setUseElapsedTime(!stop_.cpu_clock());  // CBC counts the process CPU time otherwise
    if (stop_.has_time_limit()) cbc.setMaximumSeconds(std::max(0.0, stop_.remaining()));
    if (node_limit >= 0) cbc.setMaximumNodes(static_cast<int>(node_limit));
    if (params_.gap > 0.0) cbc.setAllowableFractionGap(params_.gap);
    const std::int64_t strong = params_.strong >= 0 ? params_.strong : (hard ? kHardStrong : 0);
    cbc.setNumberStrong(static_cast<int>(strong));
    if (step_ > 0.0) cbc.setCutoffIncrement(step_);
    cbc.setMaximumCutPassesAtRoot(-200);  // negative: keep going while cuts are found
    cbc.setMaximumCutPasses(static_cast<int>(params_.passes));
    cbc.setNumberBeforeTrust(static_cast<int>(params_.trust));
  }

  // With y_first, branch on nodes first (priorities y, travel, task); otherwise CBC's
  // pseudo-costs choose among all columns: on pr76-gen4-70 (exact blossoms, no strong
  // branching) half the nodes (17438 against 35564) and 99 s against 111 s to the proof.
  void set_priorities(CbcModel& cbc, bool hard) const {
    const bool y_first = params_.y_first >= 0 ? params_.y_first != 0 : !hard;
    cbc.findIntegers(true);
    const auto& cols = shared_->model->columns();
    for (int k = 0; y_first && k < cbc.numberObjects(); ++k) {
      OsiObject* object = cbc.modifiableObject(k);
      const auto* simple = dynamic_cast<const CbcSimpleInteger*>(object);
      if (simple == nullptr) continue;
      const Column& c = cols[static_cast<std::size_t>(
          shared_->core[static_cast<std::size_t>(simple->columnNumber())])];
      object->setPriority(c.kind == ColumnKind::Node ? 1 : (c.kind == ColumnKind::Travel ? 2 : 3));
    }
  }

  // The incumbent: the warm route or a better one from an earlier pass, as CBC's solution
  // when it lies in the LP's columns (and params.warm_incumbent), else as a cutoff.
  void set_incumbent(CbcModel& cbc) const {
    if (shared_->best.nodes.empty()) return;
    const int lp_cols = shared_->lp_columns();
    const std::vector<double> inc = shared_->model->encode(shared_->best);
    bool in_core = !inc.empty();
    std::vector<double> lp_inc(static_cast<std::size_t>(lp_cols), 0.0);
    for (std::size_t c = 0; in_core && c < inc.size(); ++c) {
      const int k = shared_->to_core[c];
      if (k >= 0) {
        lp_inc[static_cast<std::size_t>(k)] = inc[c];
      } else if (inc[c] != 0.0) {
        in_core = false;
      }
    }
    for (const int c : fixed_one_) {
      if (in_core && inc[static_cast<std::size_t>(c)] == 0.0) in_core = false;
    }
    if (in_core && params_.warm_incumbent) {
      cbc.setBestSolution(lp_inc.data(), lp_cols, -shared_->best_weight, false);
    } else {
      cbc.setCutoff(-shared_->best_weight - step_);  // the route is kept here, outside CBC
    }
  }

  // One CBC search from the root LP.
  Pass cbc_search(bool hard, std::int64_t node_limit) {
    Pass pass;
    CbcModel cbc(solver_);
    configure(cbc, hard, node_limit);
    LazyCuts generator(shared_);
    cbc.addCutGenerator(&generator, 1, "gsec", true, true, false, 1);
    CbcCutGenerator* g = cbc.cutGenerator(cbc.numberCutGenerators() - 1);
    g->setMustCallAgain(true);
    g->setGlobalCuts(true);
    CbcCompareObjective best_first;
    if (params_.best_first) cbc.setNodeComparison(best_first);
    Guard guard(shared_);
    cbc.passInEventHandler(&guard);

    LpRouteHeuristic lp_route(cbc, shared_);
    cbc.addHeuristic(&lp_route);
    CbcRounding rounding(cbc);
    CbcHeuristicFPump pump(cbc);
    CbcHeuristicDiveCoefficient dive(cbc);
    CbcHeuristicRINS rins(cbc);
    CbcHeuristicLocal local(cbc);
    if (params_.heuristics) {
      cbc.addHeuristic(&rounding);
      cbc.addHeuristic(&pump);
      cbc.addHeuristic(&dive);
      cbc.addHeuristic(&rins);
      cbc.addHeuristic(&local);
    }
    set_priorities(cbc, hard);
    set_incumbent(cbc);

    cbc.branchAndBound();

    out_.nodes += cbc.getNodeCount();
    shared_->node_offset += cbc.getNodeCount();
    pass.node_limit = cbc.isNodeLimitReached() && !cbc.isSecondsLimitReached();
    const bool stopped = cbc.isSecondsLimitReached() || cbc.status() == 1 ||
                         cbc.isNodeLimitReached() || cbc.isSolutionLimitReached();
    pass.finished = !stopped && cbc.status() == 0;
    if (cbc.bestSolution() != nullptr && cbc.getNumCols() == shared_->lp_columns()) {
      const OpModel& model = *shared_->model;
      std::vector<double> full;
      const double* x = shared_->expand(cbc.bestSolution(), full);
      Route r = model.extract_route(x);
      const double w = model.weight_of(x);
      if (!r.nodes.empty() && validate(model.mission(), r).ok() && w > shared_->best_weight) {
        shared_->best = std::move(r);
        shared_->best_weight = w;
      }
    }
    pass.bound = -cbc.getBestPossibleObjValue();
    return pass;
  }

  OsiClpSolverInterface& solver_;
  std::shared_ptr<SearchState> shared_;
  const ExactParams& params_;
  const StopCondition& stop_;
  bool verbose_;
  int threads_;
  double step_;
  const std::vector<int>& fixed_one_;
  CbcOutcome& out_;
};

// Without a route better than the warm start: the LP itself infeasible (no route at all),
// or nothing beats the warm route.
CbcOutcome nothing_better(const OpModel& model, const std::vector<double>& warm, double warm_weight,
                          CbcOutcome out) {
  out.finished = true;
  out.proven_infeasible = warm.empty();
  out.bound = warm.empty() ? -kInfinity : warm_weight;
  out.weight = warm_weight;
  if (!warm.empty()) out.route = model.extract_route(warm.data());
  return out;
}

}  // namespace

CbcOutcome run_cbc(const OpModel& model, std::vector<double> warm, double warm_weight,
                   const StopCondition& stop, const ExactParams& params, bool verbose, int threads,
                   const std::function<void(std::vector<double>&, double&)>& improve_warm,
                   const std::vector<std::uint8_t>& start_core, bool core_only) {
  CbcOutcome out;
  auto shared = std::make_shared<SearchState>(model);
  shared->stop = &stop;
  shared->separator.set_blossoms(params.blossom);
  shared->separator.set_exact_blossoms(params.blossom_exact);
  shared->separator.set_recording(true);
  shared->separator.set_blossoms_with_gsecs_after(
      params.blossoms_with_gsecs >= 0 ? params.blossoms_with_gsecs
                                      : (params.own_tree ? kOwnTreeBlossomsWithGsecsAfter : -1));

  // 1. The root: the cut loop and pricing.
  RootLoop root(model, *shared, params, stop, start_core);
  OsiClpSolverInterface& solver = root.solver();
  out.lp_bound = root.solve_first();
  bool root_complete = root.run();
  if (improve_warm) improve_warm(warm, warm_weight);
  out.root_seconds = stop.elapsed();
  out.root_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  if (root.pricing() && !root.priced()) out.root_bound = root.priced_bound();
  out.priced = root.priced_pairs();

  // 2. The root's fixings. Integral weights (OPLib, Tsiligirides): a better route is worth
  // at least one more, so anything bounded below incumbent + 1 is pruned.
  const double step = integral_objective(model) ? 1.0 - kStepTolerance : 0.0;
  const RootFixing fixing = fix_at_root(root, *shared, params.rc_fixing && !warm.empty(),
                                        out.root_bound, warm_weight, step, core_only, out.priced);
  out.fixed = fixing.fixed_count;
  out.fixed_one = static_cast<std::int64_t>(fixing.fixed_one.size());
  std::tie(out.root_cuts_kept, out.root_cut_elements) = keep_binding_cuts(root, *shared, fixing);
  // The fixings may leave an integral LP that is not a route: cut until it is a route or
  // fractional again (CBC takes an integral first LP solution without the cut generator).
  if (root_complete && !fixing.fixed.empty()) {
    root_complete = root.cut_again();
    if (!solver.isProvenOptimal()) root_complete = true;  // infeasible: nothing beats the warm
  }
  out.root_rounds = root.rounds();
  if (solver.isProvenPrimalInfeasible()) return nothing_better(model, warm, warm_weight, out);
  if (!fixing.fixed.empty() && out.fixed > 0) drop_fixed_columns(solver, *shared, fixing.fixed);

  // 3. The tree.
  if (!warm.empty()) {
    shared->best = model.extract_route(warm.data());
    shared->best_weight = warm_weight;
  }
  TreeStage trees(solver, shared, params, stop, verbose, threads, step, fixing.fixed_one, out);
  Pass pass = trees.run();
  if (trees.lost_better()) {
    pass.finished = false;
    pass.bound = std::max(pass.bound, shared->killed_bound);
  }
  if (!root.priced()) {  // the tree searched the core only: the routes outside keep the root's
                         // bound
    pass.finished = false;
    pass.bound = std::max(pass.bound, root.priced_bound());
  }
  out.cuts = shared->cuts;
  out.blossoms = shared->separator.stats().blossom;
  out.rejected = shared->rejected;
  out.finished = root_complete && pass.finished;
  out.proven_infeasible = out.finished && shared->best.nodes.empty() && warm.empty();
  out.route = shared->best;
  out.weight = shared->best_weight;
  if (out.route.nodes.empty()) {
    out.bound = out.finished ? -kInfinity : pass.bound;
  } else if (out.finished && params.gap == 0.0) {
    out.bound = out.weight;
  } else {
    out.bound = std::max(out.weight, pass.bound);
  }
  return out;
}

}  // namespace auvplan::exact
