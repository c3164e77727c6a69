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
#include <CglKnapsackCover.hpp>
#include <CoinPackedMatrix.hpp>
#include <CoinPackedVector.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>
// clang-format on
#include <cmath>
#include <memory>

#include "auvplan/eval/validator.hpp"
#include "greedy.hpp"
#include "separation.hpp"

namespace auvplan::exact {
namespace {

// State shared by CBC's clones of the generator and the handler.
struct Shared {
  const OpModel* model = nullptr;
  const StopCondition* stop = nullptr;
  Separator separator;
  std::vector<SparseRow> buffer;
  Route best;
  double best_weight = -kInfinity;
  std::int64_t cuts = 0;
  std::int64_t rejected = 0;
  // LP heuristic throttle: after many calls without a better route it runs at fewer nodes
  // (on the OPLib gen4 set it took 40 % of the time once the warm start was optimal).
  std::int64_t heuristic_ticks = 0;
  std::int64_t heuristic_fails = 0;
  explicit Shared(const OpModel& m) : model(&m), separator(m) {}
};

class LazyCuts final : public CglCutGenerator {
 public:
  explicit LazyCuts(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}
  CglCutGenerator* clone() const override { return new LazyCuts(*this); }
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs,
                    const CglTreeInfo /*info*/ = CglTreeInfo()) override {
    // A heuristic's sub-model has other columns: our cuts are written for the main one.
    if (si.getNumCols() != static_cast<int>(shared_->model->columns().size())) return;
    auto& buf = shared_->buffer;
    buf.clear();
    shared_->separator.separate(si.getColSolution(), buf);
    for (const SparseRow& r : buf) {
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
  std::shared_ptr<Shared> shared_;
};

class Guard final : public CbcEventHandler {
 public:
  explicit Guard(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}
  CbcEventHandler* clone() const override { return new Guard(*this); }
  CbcAction event(CbcEvent which) override {
    if (which == beforeSolution2) {
      // CBC's RINS / small-B&B heuristics run sub-models (fewer or presolved columns) that
      // clone this handler; their solutions reach the main model, and are judged, only
      // through its own beforeSolution2. Reading them against our columns would overrun.
      if (model_->parentModel() != nullptr ||
          model_->getNumCols() != static_cast<int>(shared_->model->columns().size())) {
        return noAction;
      }
      const double* x = model_->bestSolution();
      if (x == nullptr) return noAction;
      Route route = shared_->model->extract_route(x);
      const bool ok = !route.nodes.empty() && validate(shared_->model->mission(), route).ok();
      if (!ok) {
        ++shared_->rejected;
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
      if (shared_->stop->should_stop(model_->getNodeCount(), 0, shared_->best_weight)) return stop;
    }
    return noAction;
  }

 private:
  std::shared_ptr<Shared> shared_;
};

// Rounds the node's LP solution into a route: walk from the start along the largest
// travel values while the destination stays reachable in time, close the route by a
// shortest way, then insert nodes greedily with scores biased by their y values.
class LpRouteHeuristic final : public CbcHeuristic {
 public:
  LpRouteHeuristic(CbcModel& cbc, std::shared_ptr<Shared> shared)
      : CbcHeuristic(cbc), shared_(std::move(shared)) {
    setHeuristicName("lp-route");
  }
  CbcHeuristic* clone() const override { return new LpRouteHeuristic(*this); }
  void resetModel(CbcModel* cbc) override { model_ = cbc; }
  bool shouldHeurRun(int /*whereFrom*/) override { return true; }

  int solution(double& objective, double* new_solution) override {
    const std::int64_t interval = 1 + std::min<std::int64_t>(49, shared_->heuristic_fails / 10);
    if (++shared_->heuristic_ticks % interval != 0) return 0;
    const int found = round_lp(objective, new_solution);
    shared_->heuristic_fails = found != 0 ? 0 : shared_->heuristic_fails + 1;
    return found;
  }

 private:
  int round_lp(double& objective, double* new_solution) {
    const OpModel& om = *shared_->model;
    const Mission& m = om.mission();
    const double* x = model_->solver()->getColSolution();
    if (x == nullptr) return 0;
    const auto n = static_cast<NodeIndex>(om.nodes());
    const NodeIndex s = om.start();
    const NodeIndex d = om.destination();
    const double budget = m.time_available();
    visited_.assign(static_cast<std::size_t>(n), 0);
    Route seed;
    seed.nodes.push_back(s);
    visited_[static_cast<std::size_t>(s)] = 1;
    double time = m.node_time(s);
    NodeIndex cur = s;
    while (true) {
      NodeIndex next = -1;
      double best = 0.05;
      double leg_best = 0.0;
      for (const int pi : om.pairs_at(cur)) {
        const Pair& p = om.pairs()[static_cast<std::size_t>(pi)];
        const NodeIndex v = p.a == cur ? p.b : p.a;
        if (v == d || visited_[static_cast<std::size_t>(v)] != 0) continue;
        const int c = om.directed() ? p.travel[p.a == cur ? 0 : 1] : p.travel[0];
        if (c < 0 || x[c] <= best) continue;
        const double leg = om.columns()[static_cast<std::size_t>(c)].time +
                           (p.task >= 0 ? m.edge(p.edge).task.duration : 0.0);
        if (time + leg + m.node_time(v) + om.time_to_destination(v) > budget) continue;
        best = x[c];
        next = v;
        leg_best = leg;
      }
      if (next < 0) break;
      time += leg_best + m.node_time(next);
      visited_[static_cast<std::size_t>(next)] = 1;
      seed.nodes.push_back(next);
      cur = next;
    }
    // Close by the shortest way; give up when it crosses the walk.
    for (NodeIndex v = om.toward_destination(cur); v >= 0; v = om.toward_destination(v)) {
      if (v != d && visited_[static_cast<std::size_t>(v)] != 0) return 0;
      seed.nodes.push_back(v);
      if (v == d) break;
      visited_[static_cast<std::size_t>(v)] = 1;
    }
    if (seed.nodes.back() != d) return 0;
    if (om.closed() && seed.nodes.size() < 4) seed.nodes.clear();
    bias_.assign(static_cast<std::size_t>(n), 0.2);
    for (NodeIndex i = 0; i < n; ++i) {
      const int c = om.node_col(i);
      if (c >= 0) bias_[static_cast<std::size_t>(i)] += x[c];
    }
    const Route route = greedy_route(m, seed, &bias_);
    if (route.nodes.empty()) return 0;
    const std::vector<double> v = om.encode(route);
    if (v.empty()) return 0;
    const double w = om.weight_of(v.data());
    if (-w >= objective - 1e-9) return 0;
    std::copy(v.begin(), v.end(), new_solution);
    objective = -w;
    return 1;
  }

  std::shared_ptr<Shared> shared_;
  std::vector<std::uint8_t> visited_;
  std::vector<double> bias_;
};

}  // namespace

CbcOutcome run_cbc(const OpModel& model, const std::vector<double>& warm, double warm_weight,
                   const StopCondition& stop, const ExactParams& params, bool verbose) {
  CbcOutcome out;
  const auto& cols = model.columns();
  const int ncols = static_cast<int>(cols.size());
  std::vector<double> obj(cols.size()), lb(cols.size()), ub(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    obj[c] = -cols[c].weight;  // CBC minimises
    lb[c] = cols[c].lb;
    ub[c] = cols[c].ub;
  }
  CoinPackedMatrix matrix(false, 0, 0);
  matrix.setDimensions(0, ncols);
  std::vector<double> rlo, rhi;
  for (const SparseRow& r : model.rows()) {
    matrix.appendRow(CoinPackedVector(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data()));
    rlo.push_back(std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo);
    rhi.push_back(std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
  }
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadProblem(matrix, lb.data(), ub.data(), obj.data(), rlo.data(), rhi.data());
  for (int c = 0; c < ncols; ++c) solver.setInteger(c);

  // The root cutting-plane loop runs here on plain CLP, before CBC: CBC accepts an integral
  // first LP solution without calling the lazy-cut generator (only the guard would see it,
  // and a killed root solution ends CBC's search), and a tight root LP helps its heuristics.
  auto shared = std::make_shared<Shared>(model);
  shared->stop = &stop;
  shared->separator.set_blossoms(params.blossom);
  solver.initialSolve();
  out.lp_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  std::vector<SparseRow> root_cuts;
  bool root_complete = false;  // an interrupted loop may leave an integral non-route LP
  while (solver.isProvenOptimal() && !stop.should_stop(0)) {
    root_cuts.clear();
    if (shared->separator.separate(solver.getColSolution(), root_cuts) == 0) {
      root_complete = true;
      break;
    }
    for (const SparseRow& r : root_cuts) {
      solver.addRow(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data(),
                    std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo,
                    std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
    }
    shared->cuts += static_cast<std::int64_t>(root_cuts.size());
    solver.resolve();
  }
  out.root_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  // Root reduced-cost fixing: a column whose reduced cost alone takes the root bound below
  // the incumbent can never be in a better route. This empties most of a dense graph.
  if (params.rc_fixing && !warm.empty() && solver.isProvenOptimal()) {
    const double* rc = solver.getReducedCost();
    const double* x = solver.getColSolution();
    const double slack = out.root_bound - warm_weight;
    for (int c = 0; c < ncols; ++c) {
      if (x[c] < 1e-9 && cols[static_cast<std::size_t>(c)].lb == 0.0 && rc[c] > slack + 1e-6) {
        solver.setColUpper(c, 0.0);
        ++out.fixed;
      }
    }
    solver.resolve();
  }
  if (solver.isProvenPrimalInfeasible()) {
    out.finished = warm.empty();
    out.proven_infeasible = warm.empty();
    out.bound = warm.empty() ? -kInfinity : warm_weight;
    out.weight = warm_weight;
    if (!warm.empty()) out.route = model.extract_route(warm.data());
    return out;
  }

  CbcModel cbc(solver);
  const int log = static_cast<int>(params.log > 0 ? params.log : (verbose ? 1 : 0));
  cbc.setLogLevel(log);
  cbc.messageHandler()->setLogLevel(log);
  cbc.solver()->messageHandler()->setLogLevel(0);
  cbc.setNumberThreads(0);
  cbc.setUseElapsedTime(true);
  if (stop.has_time_limit()) cbc.setMaximumSeconds(std::max(0.0, stop.remaining()));
  if (params.gap > 0.0) cbc.setAllowableFractionGap(params.gap);
  cbc.setNumberStrong(static_cast<int>(params.strong));
  cbc.setMaximumCutPassesAtRoot(-200);  // negative: keep going while cuts are found
  cbc.setMaximumCutPasses(50);

  LazyCuts generator(shared);
  cbc.addCutGenerator(&generator, 1, "gsec", true, true, false, 1);
  CbcCutGenerator* g = cbc.cutGenerator(cbc.numberCutGenerators() - 1);
  g->setMustCallAgain(true);
  g->setGlobalCuts(true);
  CglKnapsackCover cover;
  if (params.cover) cbc.addCutGenerator(&cover, 1, "cover");
  CbcCompareObjective best_first;
  if (params.best_first) cbc.setNodeComparison(best_first);
  Guard guard(shared);
  cbc.passInEventHandler(&guard);

  LpRouteHeuristic lp_route(cbc, shared);
  cbc.addHeuristic(&lp_route);
  if (params.heuristics) {
    CbcRounding rounding(cbc);
    cbc.addHeuristic(&rounding);
    CbcHeuristicFPump pump(cbc);
    cbc.addHeuristic(&pump);
    CbcHeuristicDiveCoefficient dive(cbc);
    cbc.addHeuristic(&dive);
    CbcHeuristicRINS rins(cbc);
    cbc.addHeuristic(&rins);
    CbcHeuristicLocal local(cbc);
    cbc.addHeuristic(&local);
  }

  // Branch on nodes first: fixing y_i settles far more than fixing one edge.
  cbc.findIntegers(true);
  for (int k = 0; k < cbc.numberObjects(); ++k) {
    OsiObject* object = cbc.modifiableObject(k);
    const auto* simple = dynamic_cast<const CbcSimpleInteger*>(object);
    if (simple == nullptr) continue;
    const Column& c = cols[static_cast<std::size_t>(simple->columnNumber())];
    object->setPriority(c.kind == ColumnKind::Node ? 1 : (c.kind == ColumnKind::Travel ? 2 : 3));
  }

  if (!warm.empty()) {
    cbc.setBestSolution(warm.data(), ncols, -warm_weight, false);
    shared->best = model.extract_route(warm.data());
    shared->best_weight = warm_weight;
  }

  cbc.branchAndBound();

  out.nodes = cbc.getNodeCount();
  out.cuts = shared->cuts;
  out.blossoms = shared->separator.stats().blossom;
  out.rejected = shared->rejected;
  const bool stopped = cbc.isSecondsLimitReached() || cbc.status() == 1 ||
                       cbc.isNodeLimitReached() || cbc.isSolutionLimitReached();
  out.finished = root_complete && !stopped && cbc.status() == 0;
  out.proven_infeasible = out.finished && cbc.bestSolution() == nullptr;
  if (cbc.bestSolution() != nullptr) {
    Route r = model.extract_route(cbc.bestSolution());
    const double w = model.weight_of(cbc.bestSolution());
    if (!r.nodes.empty() && validate(model.mission(), r).ok() && w > shared->best_weight) {
      shared->best = std::move(r);
      shared->best_weight = w;
    }
  }
  out.route = shared->best;
  out.weight = shared->best_weight;
  if (out.route.nodes.empty()) {
    out.bound = out.finished ? -kInfinity : -cbc.getBestPossibleObjValue();
  } else if (out.finished && params.gap == 0.0) {
    out.bound = out.weight;
  } else {
    out.bound = std::max(out.weight, -cbc.getBestPossibleObjValue());
  }
  return out;
}

}  // namespace auvplan::exact
