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
#include <CoinPackedMatrix.hpp>
#include <CoinPackedVector.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>
// clang-format on
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>

#include "auvplan/eval/validator.hpp"
#include "clp_bridge.hpp"
#include "dense_lp.hpp"
#include "lp_rounding.hpp"
#include "own_tree.hpp"
#include "pricing.hpp"
#include "search_state.hpp"
#include "separation.hpp"

namespace auvplan::exact {
namespace {

constexpr double kStepTolerance = 1e-4;
constexpr std::int64_t kHardStrong = 10;  // strong-branching candidates after escalation
constexpr double kZeroDual = 1e-9;        // a root cut with a smaller dual value leaves the LP
constexpr std::int64_t kPurgeEvery = 10;  // root rounds between purges of slack cuts
constexpr int kDenseRootRows = 600;       // the root's cut loop on DenseLp up to this many rows
constexpr std::int64_t kDenseRootIterations = 5000;
constexpr int kLostSearches = 3;  // searches again after one that may have lost a better route
constexpr double kPriceTolerance = 1e-7;  // a pair joins the core below this reduced cost
constexpr std::size_t kPriceBatch = 100;  // pairs that join a round of pricing, at most
// The automatic blossoms_with_gsecs of the own tree: after 30 root rounds a round that finds
// GSECs separates blossoms too. G2 mission 3's unions end their root loops after 40-70
// rounds instead of 170-235 (at 0.11-0.13 s instead of 0.17-0.19 s, the same bound); tour
// merging at 0.3 s, two threads, G2 missions 1-10, seeds 1-20: 179 / 200 optima against
// 171. From the first round: mission 10 lost (7 -> 4 / 10). CBC's searches keep GSECs first
// (OPLib n <= 100 without pr76-gen4-70: 27.3 s against 25.7 s).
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

// Drops from the dense root LP the cuts of this loop (`pending`, the last rows of `lp`; the
// same rows end `keep`) that are slack at its solution, in both lists alike: the inverse's
// cost a pivot grows with the square of the rows, and a long root loop of blossoms would
// otherwise reach the dense LP's limit and go on in CLP (G2 mission 3's widened union: root
// loop 0.28 -> 0.17 s). A dropped cut that is violated again is separated again.
void purge_slack(DenseLp& lp, std::vector<SparseRow>& pending, std::vector<SparseRow>& keep) {
  const int base = lp.rows() - static_cast<int>(pending.size());
  std::vector<int> slack;
  for (int k = 0; k < static_cast<int>(pending.size()); ++k) {
    const int r = base + k;
    const double a = lp.row_activity(r);
    const SparseRow& row = pending[static_cast<std::size_t>(k)];
    if (lp.row_basic(r) && a < row.hi - 1e-6 && a > row.lo + 1e-6) slack.push_back(r);
  }
  if (slack.empty() || !lp.delete_rows(slack)) return;
  std::vector<std::uint8_t> gone(pending.size(), 0);
  for (const int r : slack) gone[static_cast<std::size_t>(r - base)] = 1;
  const std::size_t off = keep.size() - pending.size();
  std::size_t w = 0;
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (gone[k] != 0) continue;
    if (w != k) {  // a vector moved onto itself would be left empty
      pending[w] = std::move(pending[k]);
      keep[off + w] = std::move(keep[off + k]);
    }
    ++w;
  }
  pending.resize(w);
  keep.resize(off + w);
}

}  // namespace

CbcOutcome run_cbc(const OpModel& model, std::vector<double> warm, double warm_weight,
                   const StopCondition& stop, const ExactParams& params, bool verbose, int threads,
                   const std::function<void(std::vector<double>&, double&)>& improve_warm,
                   const std::vector<std::uint8_t>& start_core, bool core_only) {
  CbcOutcome out;
  const auto& cols = model.columns();
  const int ncols = static_cast<int>(cols.size());
  auto shared = std::make_shared<SearchState>(model);
  shared->stop = &stop;
  shared->separator.set_blossoms(params.blossom);
  shared->separator.set_exact_blossoms(params.blossom_exact);
  shared->separator.set_recording(true);
  shared->separator.set_blossoms_with_gsecs_after(
      params.blossoms_with_gsecs >= 0 ? params.blossoms_with_gsecs
                                      : (params.own_tree ? kOwnTreeBlossomsWithGsecsAfter : -1));
  // With a start core, the LP starts on its columns and the root prices the others in
  // (pricing.hpp); the separator writes its cuts on the core until then.
  std::optional<CorePricing> pricing;
  if (!start_core.empty()) {
    pricing.emplace(model, start_core);
    if (pricing->complete()) {
      pricing.reset();
    } else {
      shared->core = pricing->core();
      std::fill(shared->to_core.begin(), shared->to_core.end(), -1);
      for (std::size_t k = 0; k < shared->core.size(); ++k) {
        shared->to_core[static_cast<std::size_t>(shared->core[k])] = static_cast<int>(k);
      }
      shared->separator.set_fixed(pricing->outside());
    }
  }
  const std::size_t lp_n = shared->core.size();
  std::vector<double> obj(lp_n), lb(lp_n), ub(lp_n);
  for (std::size_t k = 0; k < lp_n; ++k) {
    const Column& c = cols[static_cast<std::size_t>(shared->core[k])];
    obj[k] = -c.weight;  // CBC minimises
    lb[k] = c.lb;
    ub[k] = c.ub;
  }
  CoinPackedMatrix matrix(false, 0, 0);
  matrix.setDimensions(0, static_cast<int>(lp_n));
  std::vector<double> rlo, rhi;
  for (SparseRow r : model.rows()) {
    shared->to_lp(r);
    matrix.appendRow(CoinPackedVector(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data()));
    rlo.push_back(std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo);
    rhi.push_back(std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
  }
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadProblem(matrix, lb.data(), ub.data(), obj.data(), rlo.data(), rhi.data());
  for (int k = 0; k < static_cast<int>(lp_n); ++k) solver.setInteger(k);
  // A cut of the model's columns as the LP's row (the same row while the LP has them all).
  auto lp_row = [&](const SparseRow& r) {
    SparseRow copy = r;
    if (pricing) shared->to_lp(copy);
    return copy;
  };
  std::vector<double> full_x;  // the LP's solution expanded to the model's columns

  // The root cutting-plane loop runs here on plain CLP, before CBC: CBC accepts an integral
  // first LP solution without calling the lazy-cut generator (only the guard would see it,
  // and a killed root solution ends CBC's search), and a tight root LP helps its heuristics.
  solver.initialSolve();
  out.lp_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  std::vector<SparseRow> root_cuts;
  std::vector<SparseRow> all_root_cuts;  // rows added to the LP, in order
  // The LP's rows from the model's on are the root cuts, in order: cut k is row first_cut + k.
  const int first_cut = static_cast<int>(model.rows().size());
  struct CutState {
    bool tight = false;     // at one of its bounds in the current LP solution
    bool has_dual = false;  // a dual value of at least kZeroDual
  };
  auto cut_state = [&](std::size_t k, const SparseRow& r) {
    const int row = first_cut + static_cast<int>(k);
    const double a = solver.getRowActivity()[row];
    return CutState{a >= r.hi - 1e-6 || a <= r.lo + 1e-6,
                    std::abs(solver.getRowPrice()[row]) >= kZeroDual};
  };
  // Drops the cuts in `kept` (the root cuts in the LP) that are slack with no dual value: a
  // long root loop on a dense graph otherwise drags hundreds of dense rows through every
  // re-solve (a G2 mission: 880 rows, 136 with a dual at the end).
  auto purge_slack_cuts = [&](std::vector<SparseRow>& kept) {
    std::vector<int> del;
    std::size_t w = 0;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const CutState state = cut_state(k, kept[k]);
      if (!state.tight && !state.has_dual) {
        del.push_back(first_cut + static_cast<int>(k));
      } else {
        if (w != k) kept[w] = std::move(kept[k]);
        ++w;
      }
    }
    kept.resize(w);
    if (!del.empty()) {
      solver.deleteRows(static_cast<int>(del.size()), del.data());
      solver.resolve();
    }
  };
  // Separates and re-solves until no cut is violated (true) or the clock stops it (false:
  // an interrupted loop may leave an integral non-route LP); `keep` collects the rows.
  // The same loop on the dense dual simplex while the LP is small (params.dense_root): a
  // round adds a few cuts, and CLP's re-solve costs ~1 ms of start-up and refactorisation
  // at 200 rows where the dense LP's few pivots cost ~0.1 ms (a G2 union's 112 rounds).
  // Every row goes to CLP too (`pending` until then), and CLP ends the loop from the dense
  // LP's basis (hand_over), or the pricing below goes on with the dense LP (`stay`). nullopt
  // when the dense LP hands over (too many rows, a failed solve): CLP's loop goes on.
  std::unique_ptr<DenseLp> dense;
  std::vector<SparseRow> pending;  // in the dense LP, not yet in CLP's
  auto flush_rows = [&] {
    add_rows(solver, pending);
    pending.clear();
  };
  auto hand_over = [&] {
    if (!dense) return;
    flush_rows();
    copy_basis(*dense, solver);
    dense.reset();
    solver.resolve();
  };
  auto dense_cut_loop = [&](std::vector<SparseRow>& keep, bool stay) -> std::optional<bool> {
    if (!dense) {
      const bool dense_root = params.dense_lp && (params.dense_root == 1 ||
                                                  (params.dense_root == -1 && params.own_tree));
      if (!dense_root || !solver.isProvenOptimal() || solver.getNumRows() > kDenseRootRows) {
        return std::nullopt;
      }
      dense = dense_copy(solver);
      if (!dense) return std::nullopt;
    }
    DenseLp& lp = *dense;
    std::vector<SparseRow> lp_cuts;
    // The columns that just joined may have left the LP unsolved.
    DenseLp::Status status = lp.solve(kDenseRootIterations);
    while (status == DenseLp::Status::Optimal && !stop.should_stop(0)) {
      root_cuts.clear();
      if (shared->separator.separate(shared->expand(lp.solution(), full_x), root_cuts) == 0) {
        if (stay) return true;
        hand_over();
        return solver.isProvenOptimal();
      }
      lp_cuts.clear();
      for (const SparseRow& r : root_cuts) lp_cuts.push_back(lp_row(r));
      lp.add_rows(lp_cuts);
      shared->cuts += static_cast<std::int64_t>(root_cuts.size());
      for (std::size_t k = 0; k < root_cuts.size(); ++k) {
        pending.push_back(std::move(lp_cuts[k]));
        keep.push_back(std::move(root_cuts[k]));
      }
      ++out.root_rounds;
      status = lp.solve(kDenseRootIterations);
      if (status == DenseLp::Status::Optimal && params.dense_purge > 0 &&
          lp.rows() > params.dense_purge) {
        purge_slack(lp, pending, keep);
      }
      if (status == DenseLp::Status::Optimal && lp.rows() > kDenseRootRows) {
        hand_over();
        return std::nullopt;
      }
    }
    hand_over();
    if (status == DenseLp::Status::Optimal) return false;  // stopped
    if (status == DenseLp::Status::Infeasible || !solver.isProvenOptimal()) return false;
    return std::nullopt;
  };
  auto cut_loop = [&](std::vector<SparseRow>* keep, bool stay) {
    if (keep != nullptr) {
      if (const std::optional<bool> done = dense_cut_loop(*keep, stay)) return *done;
    }
    while (solver.isProvenOptimal() && !stop.should_stop(0)) {
      root_cuts.clear();
      if (shared->separator.separate(shared->expand(solver.getColSolution(), full_x), root_cuts) ==
          0) {
        return true;
      }
      std::vector<SparseRow> lp_cuts;
      for (const SparseRow& r : root_cuts) lp_cuts.push_back(lp_row(r));
      add_rows(solver, lp_cuts);
      shared->cuts += static_cast<std::int64_t>(root_cuts.size());
      if (keep != nullptr) {
        for (SparseRow& r : root_cuts) keep->push_back(std::move(r));
      }
      solver.resolve();
      ++out.root_rounds;
      // A long root loop (params.purge_from rounds) drops its slack cuts now and then. Not
      // from the start: that changes the trees of the OPLib instances, whose loops end within
      // about 70 rounds, for the worse (pr76-gen4-70: 27 s -> 43-54 s).
      const std::int64_t since = out.root_rounds - params.purge_from;
      if (keep != nullptr && since >= 0 && since % kPurgeEvery == 0 && solver.isProvenOptimal()) {
        purge_slack_cuts(*keep);
      }
    }
    return false;
  };
  // With pricing to follow, the loop stays on the dense LP: joining columns there costs
  // nothing, where CLP would re-solve and the dense LP be built again (G2 mission 3's priced
  // union: 8-10 ms a round of pricing).
  const bool stay = pricing.has_value();
  bool root_complete = cut_loop(&all_root_cuts, stay);
  // Pricing: while a pair outside the core would raise the LP bound, the most promising join
  // and the cut loop goes on. `priced`: the root LP is that of the whole model.
  bool priced = !pricing;
  double priced_bound = kInfinity;  // with a start core: a bound on every route (Lagrangian)
  auto cut_tags = [&] {
    std::vector<int> tags(all_root_cuts.size());
    for (std::size_t k = 0; k < tags.size(); ++k) tags[k] = all_root_cuts[k].tag;
    return tags;
  };
  auto lp_rows_aligned = [&] {
    const int rows = dense ? dense->rows() : solver.getNumRows();
    return rows == static_cast<int>(model.rows().size() + all_root_cuts.size());
  };
  std::vector<double> dense_duals;
  while (pricing && root_complete && (dense || solver.isProvenOptimal()) && lp_rows_aligned()) {
    const std::vector<int> tags = cut_tags();
    const double* duals = solver.getRowPrice();
    if (dense) {
      dense_duals.resize(static_cast<std::size_t>(dense->rows()));
      for (int r = 0; r < dense->rows(); ++r) {
        dense_duals[static_cast<std::size_t>(r)] = dense->row_dual(r);
      }
      duals = dense_duals.data();
    }
    pricing->price(duals, tags, shared->separator);
    priced_bound = -(dense ? dense->objective() : solver.getObjValue()) + pricing->bound_gap();
    const std::vector<int> join = pricing->pairs_below(-kPriceTolerance, kPriceBatch);
    if (join.empty()) {
      priced = true;
      break;
    }
    out.priced += static_cast<std::int64_t>(join.size());
    // CLP takes the new columns' coefficients in every row, so it needs the rows first.
    if (dense) flush_rows();
    pricing->join(join, tags, solver, *shared, dense.get());
    if (!dense) solver.resolve();
    if (stop.should_stop(0)) {
      root_complete = false;
      break;
    }
    root_complete = cut_loop(&all_root_cuts, stay);
  }
  hand_over();
  if (improve_warm) improve_warm(warm, warm_weight);
  out.root_seconds = stop.elapsed();
  out.root_bound = solver.isProvenOptimal() ? -solver.getObjValue() : -kInfinity;
  if (pricing && !priced) out.root_bound = priced_bound;
  // Integral weights (OPLib, Tsiligirides): a better route is worth at least one more, so
  // anything bounded below incumbent + 1 is pruned.
  const double step = integral_objective(model) ? 1.0 - kStepTolerance : 0.0;
  // Root reduced-cost fixing: a column whose reduced cost alone takes the root bound below
  // the incumbent (+ step) can never be in a better route. This empties most of a dense graph.
  const bool can_fix = params.rc_fixing && !warm.empty();
  // A priced root LP is the whole model's: the pairs outside the core whose reduced cost
  // alone takes the bound below the incumbent (+ step) stay out, as fixed; the rest join
  // (`core_only`: none do, and the search is that of the core and the pairs that joined).
  // Unpriced (stopped), the search is over the core only and proves nothing.
  if (pricing && priced && !core_only) {
    const double slack = out.root_bound - warm_weight - step;
    const std::vector<int> join =
        pricing->pairs_below(can_fix ? slack + 1e-6 : kInfinity, model.pairs().size());
    out.priced += static_cast<std::int64_t>(join.size());
    pricing->join(join, cut_tags(), solver, *shared);
    if (!join.empty()) solver.resolve();
  }
  std::vector<std::uint8_t> fixed;
  if (pricing) {
    fixed = pricing->outside();
    out.fixed += std::count(fixed.begin(), fixed.end(), std::uint8_t{1});
  }
  // The LP's column of a model column (-1 outside the core).
  auto lp_col = [&](int c) { return shared->to_core[static_cast<std::size_t>(c)]; };
  std::vector<int> fixed_one;  // columns at 1 whose removal costs more than the slack
  if (can_fix && solver.isProvenOptimal()) {
    const double* rc = solver.getReducedCost();
    const double* x = solver.getColSolution();
    const double slack = out.root_bound - warm_weight - step;
    if (fixed.empty()) fixed.assign(cols.size(), 0);
    for (int k = 0; k < shared->lp_columns(); ++k) {
      const int c = shared->core[static_cast<std::size_t>(k)];
      if (x[k] < 1e-9 && cols[static_cast<std::size_t>(c)].lb == 0.0 && rc[k] > slack + 1e-6) {
        fixed[static_cast<std::size_t>(c)] = 1;
        ++out.fixed;
      } else if (x[k] > 1.0 - 1e-9 && cols[static_cast<std::size_t>(c)].lb == 0.0 &&
                 -rc[k] > slack + 1e-6) {
        fixed_one.push_back(c);
      }
    }
    out.fixed_one = static_cast<std::int64_t>(fixed_one.size());
  }
  // Only the root cuts with a non-zero dual value at the root LP stay (the others, also the
  // degenerate binding ones, are separated again when violated; the root bound is the
  // same), rewritten in their sparsest form on the columns left: the fixed columns, zero in
  // every route still searched, leave them and every later cut. On pr76-gen4-70 with exact
  // blossoms this keeps 86 rows of 3620 non-zeros instead of 276 of 23187, and CBC's nodes
  // run ~4x faster.
  shared->separator.set_fixed(fixed);
  shared->separator.set_recording(false);
  shared->separator.set_blossoms_with_gsecs_after(-1);  // the tree's rounds: GSECs first
  if (solver.isProvenOptimal() && !all_root_cuts.empty()) {
    std::vector<SparseRow> binding;
    for (std::size_t k = 0; k < all_root_cuts.size(); ++k) {
      const CutState state = cut_state(k, all_root_cuts[k]);
      if (state.tight && state.has_dual) binding.push_back(std::move(all_root_cuts[k]));
    }
    out.root_cuts_kept = static_cast<std::int64_t>(binding.size());
    std::vector<int> del(all_root_cuts.size());
    for (std::size_t k = 0; k < del.size(); ++k) del[k] = first_cut + static_cast<int>(k);
    solver.deleteRows(static_cast<int>(del.size()), del.data());
    for (SparseRow& r : binding) {
      shared->separator.reform(r);
      shared->to_lp(r);
      out.root_cut_elements += static_cast<std::int64_t>(r.idx.size());
    }
    add_rows(solver, binding);
  }
  if (!fixed.empty()) {
    for (int c = 0; c < ncols; ++c) {
      if (fixed[static_cast<std::size_t>(c)] != 0 && lp_col(c) >= 0) {
        solver.setColUpper(lp_col(c), 0.0);
      }
    }
    for (const int c : fixed_one) solver.setColLower(lp_col(c), 1.0);
  }
  if (!fixed.empty() || !all_root_cuts.empty()) solver.resolve();
  // The fixings may leave an integral LP that is not a route: cut until it is a route or
  // fractional again (CBC takes an integral first LP solution without the cut generator).
  if (root_complete && !fixed.empty()) {
    root_complete = cut_loop(nullptr, false);
    if (!solver.isProvenOptimal()) root_complete = true;  // infeasible: nothing beats the warm
  }
  if (solver.isProvenPrimalInfeasible()) {
    // Without a warm start the LP itself is infeasible; with one, nothing beats it.
    out.finished = true;
    out.proven_infeasible = warm.empty();
    out.bound = warm.empty() ? -kInfinity : warm_weight;
    out.weight = warm_weight;
    if (!warm.empty()) out.route = model.extract_route(warm.data());
    return out;
  }

  // Drop the fixed columns from the LP: CBC's per-node work scales with the columns.
  if (!fixed.empty() && out.fixed > 0) {
    std::vector<int> del;
    std::vector<int> kept;
    for (int k = 0; k < shared->lp_columns(); ++k) {
      const int c = shared->core[static_cast<std::size_t>(k)];
      if (fixed[static_cast<std::size_t>(c)] != 0) {
        del.push_back(k);
        shared->to_core[static_cast<std::size_t>(c)] = -1;
      } else {
        shared->to_core[static_cast<std::size_t>(c)] = static_cast<int>(kept.size());
        kept.push_back(c);
      }
    }
    shared->core = std::move(kept);
    solver.deleteCols(static_cast<int>(del.size()), del.data());
    for (int k = 0; k < shared->lp_columns(); ++k) solver.setInteger(k);
    solver.resolve();
  }
  const int lp_cols = shared->lp_columns();

  if (!warm.empty()) {
    shared->best = model.extract_route(warm.data());
    shared->best_weight = warm_weight;
  }
  // One CBC search from the root LP. `hard`: strong branching on 10 candidates and no
  // y-first priorities. Returns whether it ended by itself (not by a limit) and CBC's bound.
  struct Pass {
    bool finished = false;
    bool node_limit = false;
    double bound = kInfinity;
  };
  auto search = [&](bool hard, std::int64_t node_limit) {
    Pass pass;
    CbcModel cbc(solver);
    const int log = static_cast<int>(params.log > 0 ? params.log : (verbose ? 1 : 0));
    cbc.setLogLevel(log);
    cbc.messageHandler()->setLogLevel(log);
    cbc.solver()->messageHandler()->setLogLevel(0);
    cbc.setNumberThreads(0);
    cbc.setUseElapsedTime(!stop.cpu_clock());  // CBC counts the process CPU time otherwise
    if (stop.has_time_limit()) cbc.setMaximumSeconds(std::max(0.0, stop.remaining()));
    if (node_limit >= 0) cbc.setMaximumNodes(static_cast<int>(node_limit));
    if (params.gap > 0.0) cbc.setAllowableFractionGap(params.gap);
    const std::int64_t strong = params.strong >= 0 ? params.strong : (hard ? kHardStrong : 0);
    const bool y_first = params.y_first >= 0 ? params.y_first != 0 : !hard;
    cbc.setNumberStrong(static_cast<int>(strong));
    if (step > 0.0) cbc.setCutoffIncrement(step);
    cbc.setMaximumCutPassesAtRoot(-200);  // negative: keep going while cuts are found
    cbc.setMaximumCutPasses(static_cast<int>(params.passes));
    cbc.setNumberBeforeTrust(static_cast<int>(params.trust));

    LazyCuts generator(shared);
    cbc.addCutGenerator(&generator, 1, "gsec", true, true, false, 1);
    CbcCutGenerator* g = cbc.cutGenerator(cbc.numberCutGenerators() - 1);
    g->setMustCallAgain(true);
    g->setGlobalCuts(true);
    CbcCompareObjective best_first;
    if (params.best_first) cbc.setNodeComparison(best_first);
    Guard guard(shared);
    cbc.passInEventHandler(&guard);

    LpRouteHeuristic lp_route(cbc, shared);
    cbc.addHeuristic(&lp_route);
    CbcRounding rounding(cbc);
    CbcHeuristicFPump pump(cbc);
    CbcHeuristicDiveCoefficient dive(cbc);
    CbcHeuristicRINS rins(cbc);
    CbcHeuristicLocal local(cbc);
    if (params.heuristics) {
      cbc.addHeuristic(&rounding);
      cbc.addHeuristic(&pump);
      cbc.addHeuristic(&dive);
      cbc.addHeuristic(&rins);
      cbc.addHeuristic(&local);
    }

    // With y_first, branch on nodes first (priorities y, travel, task); otherwise CBC's
    // pseudo-costs choose among all columns: on pr76-gen4-70 (exact blossoms, no strong
    // branching) half the nodes (17438 against 35564) and 99 s against 111 s to the proof.
    cbc.findIntegers(true);
    for (int k = 0; y_first && k < cbc.numberObjects(); ++k) {
      OsiObject* object = cbc.modifiableObject(k);
      const auto* simple = dynamic_cast<const CbcSimpleInteger*>(object);
      if (simple == nullptr) continue;
      const Column& c = cols[static_cast<std::size_t>(
          shared->core[static_cast<std::size_t>(simple->columnNumber())])];
      object->setPriority(c.kind == ColumnKind::Node ? 1 : (c.kind == ColumnKind::Travel ? 2 : 3));
    }

    // The incumbent: the warm route or a better one from an earlier pass.
    if (!shared->best.nodes.empty()) {
      const std::vector<double> inc = model.encode(shared->best);
      bool in_core = !inc.empty();
      std::vector<double> lp_inc(static_cast<std::size_t>(lp_cols), 0.0);
      for (std::size_t c = 0; in_core && c < inc.size(); ++c) {
        const int k = shared->to_core[c];
        if (k >= 0) {
          lp_inc[static_cast<std::size_t>(k)] = inc[c];
        } else if (inc[c] != 0.0) {
          in_core = false;
        }
      }
      for (const int c : fixed_one) {
        if (in_core && inc[static_cast<std::size_t>(c)] == 0.0) in_core = false;
      }
      if (in_core && params.warm_incumbent) {
        cbc.setBestSolution(lp_inc.data(), lp_cols, -shared->best_weight, false);
      } else {
        cbc.setCutoff(-shared->best_weight - step);  // the route is kept here, outside CBC
      }
    }

    cbc.branchAndBound();

    out.nodes += cbc.getNodeCount();
    shared->node_offset += cbc.getNodeCount();
    pass.node_limit = cbc.isNodeLimitReached() && !cbc.isSecondsLimitReached();
    const bool stopped = cbc.isSecondsLimitReached() || cbc.status() == 1 ||
                         cbc.isNodeLimitReached() || cbc.isSolutionLimitReached();
    pass.finished = !stopped && cbc.status() == 0;
    if (cbc.bestSolution() != nullptr && cbc.getNumCols() == lp_cols) {
      std::vector<double> full;
      const double* x = shared->expand(cbc.bestSolution(), full);
      Route r = model.extract_route(x);
      const double w = model.weight_of(x);
      if (!r.nodes.empty() && validate(model.mission(), r).ok() && w > shared->best_weight) {
        shared->best = std::move(r);
        shared->best_weight = w;
      }
    }
    pass.bound = -cbc.getBestPossibleObjValue();
    return pass;
  };
  // Escalation: first the search that suits narrow gaps (y-first, no strong branching: the
  // paper's G1/G2 and most of OPLib close within a few hundred nodes); when it reaches
  // `escalate` nodes (500), a fresh search with strong branching and without priorities
  // (pr76-gen4-70: ~22 s to the proof instead of ~100 s; see docs/planner-exact.md).
  const bool automatic = params.strong < 0 && params.y_first < 0;
  // Exact blossoms in the tree (blossom_exact_tree passes a node) only in the escalated or
  // the single explicit search: in the short first one they cost more than they save.
  const int tree_passes = params.blossom_exact ? static_cast<int>(params.blossom_exact_tree) : 0;
  shared->exact_tree_passes = automatic ? 0 : tree_passes;
  // The killed candidates' cuts join the LP of the next search, which starts afresh.
  auto learn_lost = [&] {
    for (SparseRow& r : shared->lost_cuts) shared->to_lp(r);
    add_rows(solver, shared->lost_cuts);
    shared->lost_cuts.clear();
    shared->killed_bound = -kInfinity;
  };
  // A finished search that killed a candidate heavier than the best route may have lost the
  // better route with the killed node (OPLib berlin52-gen4-60 from a warm start of 2085:
  // "optimal" 2085, the optimum is 2089): it searches again, from the best route so far. A
  // search that still loses one, or is stopped, keeps the kill in its bound.
  auto lost_better = [&] { return shared->killed_bound > shared->best_weight + step + 1e-9; };
  auto own_tree_pass = [&] {
    const OwnTreeOutcome tree =
        own_tree_search(solver, *shared, step, params.y_first != 0, params.dense_lp, threads);
    out.nodes += tree.nodes;
    shared->node_offset += tree.nodes;
    out.own_tree = true;
    out.own_tree_dense = tree.dense;
    out.dense_fallbacks = tree.fallbacks;
    Pass p;
    p.finished = tree.finished;
    p.bound = tree.bound;
    return p;
  };
  Pass pass;
  if (params.own_tree) {
    pass = own_tree_pass();
  } else {
    pass = search(false, automatic && !stop.should_stop(0) ? params.escalate : -1);
    if (automatic && pass.node_limit && !stop.should_stop(0)) {
      out.escalated = true;
      shared->exact_tree_passes = tree_passes;
      learn_lost();
      pass = search(true, -1);
    }
    for (int again = 0;
         again < kLostSearches && pass.finished && lost_better() && !stop.should_stop(0); ++again) {
      learn_lost();
      ++out.searched_again;
      pass = search(out.escalated, -1);
    }
    // CBC still losing a heavier candidate: the own tree, which cuts off an integral
    // non-route instead of fathoming its node, ends the proof (OPLib berlin52-gen4-60: three
    // searches again, each killing a 2090, left the bound at 2090; the optimum is 2089).
    if (pass.finished && lost_better() && !stop.should_stop(0)) {
      learn_lost();
      pass = own_tree_pass();
    }
  }
  if (lost_better()) {
    pass.finished = false;
    pass.bound = std::max(pass.bound, shared->killed_bound);
  }
  if (!priced) {  // the tree searched the core only: the routes outside keep the root's bound
    pass.finished = false;
    pass.bound = std::max(pass.bound, priced_bound);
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
