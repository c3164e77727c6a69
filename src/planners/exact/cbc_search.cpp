#include "cbc_search.hpp"

// CbcModel.hpp first: the other CBC headers use its declarations without including it.
#include <CbcModel.hpp>
// clang-format off
#include <CbcCutGenerator.hpp>
#include <CbcEventHandler.hpp>
#include <CbcHeuristic.hpp>
#include <CbcHeuristicDiveCoefficient.hpp>
#include <CbcHeuristicFPump.hpp>
#include <CbcHeuristicLocal.hpp>
#include <CbcHeuristicRINS.hpp>
#include <CbcSimpleInteger.hpp>
#include <CglCutGenerator.hpp>
#include <CoinPackedMatrix.hpp>
#include <CoinPackedVector.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>
// clang-format on
#include <cmath>
#include <memory>

#include "auvplan/eval/validator.hpp"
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
  explicit Shared(const OpModel& m) : model(&m), separator(m) {}
};

class LazyCuts final : public CglCutGenerator {
 public:
  explicit LazyCuts(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}
  CglCutGenerator* clone() const override { return new LazyCuts(*this); }
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs,
                    const CglTreeInfo /*info*/ = CglTreeInfo()) override {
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
      if (shared_->stop->should_stop(0)) return stop;
    }
    return noAction;
  }

 private:
  std::shared_ptr<Shared> shared_;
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
  solver.initialSolve();
  out.lp_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  std::vector<SparseRow> root_cuts;
  while (solver.isProvenOptimal() && !stop.should_stop(0)) {
    root_cuts.clear();
    if (shared->separator.separate(solver.getColSolution(), root_cuts) == 0) break;
    for (const SparseRow& r : root_cuts) {
      solver.addRow(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data(),
                    std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo,
                    std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
    }
    shared->cuts += static_cast<std::int64_t>(root_cuts.size());
    solver.resolve();
  }
  out.root_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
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
  Guard guard(shared);
  cbc.passInEventHandler(&guard);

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
  out.rejected = shared->rejected;
  const bool stopped = cbc.isSecondsLimitReached() || cbc.status() == 1 ||
                       cbc.isNodeLimitReached() || cbc.isSolutionLimitReached();
  out.finished = !stopped && cbc.status() == 0;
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
