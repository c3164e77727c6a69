#include "root_loop.hpp"

#include <CoinPackedMatrix.hpp>
#include <CoinPackedVector.hpp>
#include <algorithm>
#include <cmath>

#include "clp_bridge.hpp"

namespace auvplan::exact {
namespace {

constexpr double kZeroDual = 1e-9;        // a root cut with a smaller dual value leaves the LP
constexpr std::int64_t kPurgeEvery = 10;  // root rounds between purges of slack cuts
constexpr int kDenseRootRows = 600;       // the root's cut loop on DenseLp up to this many rows
constexpr std::int64_t kDenseRootIterations = 5000;
constexpr double kPriceTolerance = 1e-7;  // a pair joins the core below this reduced cost
constexpr std::size_t kPriceBatch = 100;  // pairs that join a round of pricing, at most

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

RootLoop::RootLoop(const OpModel& model, SearchState& state, const ExactParams& params,
                   const StopCondition& stop, const std::vector<std::uint8_t>& start_core)
    : model_(model), state_(state), params_(params), stop_(stop) {
  if (!start_core.empty()) {
    pricing_.emplace(model, start_core);
    if (pricing_->complete()) {
      pricing_.reset();
    } else {
      state.core = pricing_->core();
      std::fill(state.to_core.begin(), state.to_core.end(), -1);
      for (std::size_t k = 0; k < state.core.size(); ++k) {
        state.to_core[static_cast<std::size_t>(state.core[k])] = static_cast<int>(k);
      }
      state.separator.set_fixed(pricing_->outside());
    }
  }
  priced_ = !pricing_;
  const auto& cols = model.columns();
  const std::size_t lp_n = state.core.size();
  std::vector<double> obj(lp_n), lb(lp_n), ub(lp_n);
  for (std::size_t k = 0; k < lp_n; ++k) {
    const Column& c = cols[static_cast<std::size_t>(state.core[k])];
    obj[k] = -c.weight;  // CBC minimises
    lb[k] = c.lb;
    ub[k] = c.ub;
  }
  CoinPackedMatrix matrix(false, 0, 0);
  matrix.setDimensions(0, static_cast<int>(lp_n));
  std::vector<double> rlo, rhi;
  for (SparseRow r : model.rows()) {
    state.to_lp(r);
    matrix.appendRow(CoinPackedVector(static_cast<int>(r.idx.size()), r.idx.data(), r.val.data()));
    rlo.push_back(std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo);
    rhi.push_back(std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
  }
  solver_.messageHandler()->setLogLevel(0);
  solver_.loadProblem(matrix, lb.data(), ub.data(), obj.data(), rlo.data(), rhi.data());
  for (int k = 0; k < static_cast<int>(lp_n); ++k) solver_.setInteger(k);
  first_cut_ = static_cast<int>(model.rows().size());
}

double RootLoop::solve_first() {
  // The root cutting-plane loop runs here on plain CLP, before CBC: CBC accepts an integral
  // first LP solution without calling the lazy-cut generator (only the guard would see it,
  // and a killed root solution ends CBC's search), and a tight root LP helps its heuristics.
  solver_.initialSolve();
  return solver_.isProvenOptimal() ? -solver_.getObjValue() : -kInfinity;
}

// A cut of the model's columns as the LP's row (the same row while the LP has them all).
SparseRow RootLoop::lp_row(const SparseRow& r) const {
  SparseRow copy = r;
  if (pricing_) state_.to_lp(copy);
  return copy;
}

RootLoop::CutState RootLoop::cut_state(std::size_t k, const SparseRow& r) const {
  const int row = first_cut_ + static_cast<int>(k);
  const double a = solver_.getRowActivity()[row];
  return CutState{a >= r.hi - 1e-6 || a <= r.lo + 1e-6,
                  std::abs(solver_.getRowPrice()[row]) >= kZeroDual};
}

// Drops the cuts in `kept` (the root cuts in the LP) that are slack with no dual value: a
// long root loop on a dense graph otherwise drags hundreds of dense rows through every
// re-solve (a G2 mission: 880 rows, 136 with a dual at the end).
void RootLoop::purge_slack_cuts(std::vector<SparseRow>& kept) {
  std::vector<int> del;
  std::size_t w = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const CutState state = cut_state(k, kept[k]);
    if (!state.tight && !state.has_dual) {
      del.push_back(first_cut_ + static_cast<int>(k));
    } else {
      if (w != k) kept[w] = std::move(kept[k]);
      ++w;
    }
  }
  kept.resize(w);
  if (!del.empty()) {
    solver_.deleteRows(static_cast<int>(del.size()), del.data());
    solver_.resolve();
  }
}

void RootLoop::flush_rows() {
  add_rows(solver_, pending_);
  pending_.clear();
}

// CLP ends the loop from the dense LP's basis.
void RootLoop::hand_over() {
  if (!dense_) return;
  flush_rows();
  copy_basis(*dense_, solver_);
  dense_.reset();
  solver_.resolve();
}

// The cut loop on the dense dual simplex while the LP is small (params.dense_root): a round
// adds a few cuts, and CLP's re-solve costs ~1 ms of start-up and refactorisation at 200
// rows where the dense LP's few pivots cost ~0.1 ms (a G2 union's 112 rounds). Every row
// goes to CLP too (`pending_` until then), and CLP ends the loop from the dense LP's basis
// (hand_over), or the pricing goes on with the dense LP (`stay`). nullopt when the dense
// LP hands over (too many rows, a failed solve): CLP's loop goes on.
std::optional<bool> RootLoop::dense_cut_loop(std::vector<SparseRow>& keep, bool stay) {
  if (!dense_) {
    const bool dense_root = params_.dense_lp && (params_.dense_root == 1 ||
                                                 (params_.dense_root == -1 && params_.own_tree));
    if (!dense_root || !solver_.isProvenOptimal() || solver_.getNumRows() > kDenseRootRows) {
      return std::nullopt;
    }
    dense_ = dense_copy(solver_);
    if (!dense_) return std::nullopt;
  }
  DenseLp& lp = *dense_;
  std::vector<SparseRow> lp_cuts;
  // The columns that just joined may have left the LP unsolved.
  DenseLp::Status status = lp.solve(kDenseRootIterations);
  while (status == DenseLp::Status::Optimal && !stop_.should_stop(0)) {
    scratch_.clear();
    if (state_.separator.separate(state_.expand(lp.solution(), full_x_), scratch_) == 0) {
      if (stay) return true;
      hand_over();
      return solver_.isProvenOptimal();
    }
    lp_cuts.clear();
    for (const SparseRow& r : scratch_) lp_cuts.push_back(lp_row(r));
    lp.add_rows(lp_cuts);
    state_.cuts += static_cast<std::int64_t>(scratch_.size());
    for (std::size_t k = 0; k < scratch_.size(); ++k) {
      pending_.push_back(std::move(lp_cuts[k]));
      keep.push_back(std::move(scratch_[k]));
    }
    ++rounds_;
    status = lp.solve(kDenseRootIterations);
    if (status == DenseLp::Status::Optimal && params_.dense_purge > 0 &&
        lp.rows() > params_.dense_purge) {
      purge_slack(lp, pending_, keep);
    }
    if (status == DenseLp::Status::Optimal && lp.rows() > kDenseRootRows) {
      hand_over();
      return std::nullopt;
    }
  }
  hand_over();
  if (status == DenseLp::Status::Optimal) return false;  // stopped
  if (status == DenseLp::Status::Infeasible || !solver_.isProvenOptimal()) return false;
  return std::nullopt;
}

// `keep` collects the rows (nullptr: the cuts are not recorded, and never purged).
bool RootLoop::cut_loop(std::vector<SparseRow>* keep, bool stay) {
  if (keep != nullptr) {
    if (const std::optional<bool> done = dense_cut_loop(*keep, stay)) return *done;
  }
  while (solver_.isProvenOptimal() && !stop_.should_stop(0)) {
    scratch_.clear();
    if (state_.separator.separate(state_.expand(solver_.getColSolution(), full_x_), scratch_) ==
        0) {
      return true;
    }
    std::vector<SparseRow> lp_cuts;
    for (const SparseRow& r : scratch_) lp_cuts.push_back(lp_row(r));
    add_rows(solver_, lp_cuts);
    state_.cuts += static_cast<std::int64_t>(scratch_.size());
    if (keep != nullptr) {
      for (SparseRow& r : scratch_) keep->push_back(std::move(r));
    }
    solver_.resolve();
    ++rounds_;
    // A long root loop (params.purge_from rounds) drops its slack cuts now and then. Not
    // from the start: that changes the trees of the OPLib instances, whose loops end within
    // about 70 rounds, for the worse (pr76-gen4-70: 27 s -> 43-54 s).
    const std::int64_t since = rounds_ - params_.purge_from;
    if (keep != nullptr && since >= 0 && since % kPurgeEvery == 0 && solver_.isProvenOptimal()) {
      purge_slack_cuts(*keep);
    }
  }
  return false;
}

std::vector<int> RootLoop::cut_tags() const {
  std::vector<int> tags(cuts_.size());
  for (std::size_t k = 0; k < tags.size(); ++k) tags[k] = cuts_[k].tag;
  return tags;
}

bool RootLoop::lp_rows_aligned() const {
  const int rows = dense_ ? dense_->rows() : solver_.getNumRows();
  return rows == static_cast<int>(model_.rows().size() + cuts_.size());
}

// One round of pricing: the most promising pairs outside the core that would raise the LP
// bound join it. False when none would (priced_) or the clock stopped it.
bool RootLoop::price_round() {
  const std::vector<int> tags = cut_tags();
  const double* duals = solver_.getRowPrice();
  if (dense_) {
    dense_duals_.resize(static_cast<std::size_t>(dense_->rows()));
    for (int r = 0; r < dense_->rows(); ++r) {
      dense_duals_[static_cast<std::size_t>(r)] = dense_->row_dual(r);
    }
    duals = dense_duals_.data();
  }
  pricing_->price(duals, tags, state_.separator);
  priced_bound_ = -(dense_ ? dense_->objective() : solver_.getObjValue()) + pricing_->bound_gap();
  const std::vector<int> join = pricing_->pairs_below(-kPriceTolerance, kPriceBatch);
  if (join.empty()) {
    priced_ = true;
    return false;
  }
  priced_pairs_ += static_cast<std::int64_t>(join.size());
  // CLP takes the new columns' coefficients in every row, so it needs the rows first.
  if (dense_) flush_rows();
  pricing_->join(join, tags, solver_, state_, dense_.get());
  if (!dense_) solver_.resolve();
  return true;
}

bool RootLoop::run() {
  // With pricing to follow, the loop stays on the dense LP: joining columns there costs
  // nothing, where CLP would re-solve and the dense LP be built again (G2 mission 3's priced
  // union: 8-10 ms a round of pricing).
  const bool stay = pricing_.has_value();
  bool complete = cut_loop(&cuts_, stay);
  // Pricing: while a pair outside the core would raise the LP bound, the most promising join
  // and the cut loop goes on.
  while (pricing_ && complete && (dense_ || solver_.isProvenOptimal()) && lp_rows_aligned()) {
    if (!price_round()) break;
    if (stop_.should_stop(0)) {
      complete = false;
      break;
    }
    complete = cut_loop(&cuts_, stay);
  }
  hand_over();
  return complete;
}

RootFixing fix_at_root(RootLoop& root, SearchState& state, bool fix, double root_bound,
                       double warm_weight, double step, bool core_only, std::int64_t& priced) {
  OsiClpSolverInterface& solver = root.solver();
  std::optional<CorePricing>& pricing = root.pricing();
  const OpModel& model = *state.model;
  const auto& cols = model.columns();
  const double slack = root_bound - warm_weight - step;
  // A priced root LP is the whole model's: the pairs outside the core whose reduced cost
  // alone takes the bound below the incumbent (+ step) stay out, as fixed; the rest join
  // (`core_only`: none do, and the search is that of the core and the pairs that joined).
  // Unpriced (stopped), the search is over the core only and proves nothing.
  if (pricing && root.priced() && !core_only) {
    const std::vector<int> join =
        pricing->pairs_below(fix ? slack + 1e-6 : kInfinity, model.pairs().size());
    priced += static_cast<std::int64_t>(join.size());
    pricing->join(join, root.cut_tags(), solver, state);
    if (!join.empty()) solver.resolve();
  }
  RootFixing out;
  if (pricing) {
    out.fixed = pricing->outside();
    out.fixed_count += std::count(out.fixed.begin(), out.fixed.end(), std::uint8_t{1});
  }
  // Root reduced-cost fixing: a column whose reduced cost alone takes the root bound below
  // the incumbent (+ step) can never be in a better route. This empties most of a dense
  // graph; a column at 1 whose removal costs more than the slack stays at 1.
  if (fix && solver.isProvenOptimal()) {
    const double* rc = solver.getReducedCost();
    const double* x = solver.getColSolution();
    if (out.fixed.empty()) out.fixed.assign(cols.size(), 0);
    for (int k = 0; k < state.lp_columns(); ++k) {
      const int c = state.core[static_cast<std::size_t>(k)];
      if (x[k] < 1e-9 && cols[static_cast<std::size_t>(c)].lb == 0.0 && rc[k] > slack + 1e-6) {
        out.fixed[static_cast<std::size_t>(c)] = 1;
        ++out.fixed_count;
      } else if (x[k] > 1.0 - 1e-9 && cols[static_cast<std::size_t>(c)].lb == 0.0 &&
                 -rc[k] > slack + 1e-6) {
        out.fixed_one.push_back(c);
      }
    }
  }
  return out;
}

std::pair<std::int64_t, std::int64_t> keep_binding_cuts(RootLoop& root, SearchState& state,
                                                        const RootFixing& fixing) {
  OsiClpSolverInterface& solver = root.solver();
  std::vector<SparseRow>& cuts = root.cuts();
  std::int64_t kept = 0;
  std::int64_t elements = 0;
  // Only the root cuts with a non-zero dual value at the root LP stay (the others, also the
  // degenerate binding ones, are separated again when violated; the root bound is the
  // same), rewritten in their sparsest form on the columns left: the fixed columns, zero in
  // every route still searched, leave them and every later cut. On pr76-gen4-70 with exact
  // blossoms this keeps 86 rows of 3620 non-zeros instead of 276 of 23187, and CBC's nodes
  // run ~4x faster.
  state.separator.set_fixed(fixing.fixed);
  state.separator.set_recording(false);
  state.separator.set_blossoms_with_gsecs_after(-1);  // the tree's rounds: GSECs first
  if (solver.isProvenOptimal() && !cuts.empty()) {
    std::vector<SparseRow> binding;
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      const RootLoop::CutState cut = root.cut_state(k, cuts[k]);
      if (cut.tight && cut.has_dual) binding.push_back(std::move(cuts[k]));
    }
    kept = static_cast<std::int64_t>(binding.size());
    std::vector<int> del(cuts.size());
    for (std::size_t k = 0; k < del.size(); ++k) del[k] = root.first_cut() + static_cast<int>(k);
    solver.deleteRows(static_cast<int>(del.size()), del.data());
    for (SparseRow& r : binding) {
      state.separator.reform(r);
      state.to_lp(r);
      elements += static_cast<std::int64_t>(r.idx.size());
    }
    add_rows(solver, binding);
  }
  if (!fixing.fixed.empty()) {
    for (int c = 0; c < static_cast<int>(fixing.fixed.size()); ++c) {
      const int k = state.to_core[static_cast<std::size_t>(c)];
      if (fixing.fixed[static_cast<std::size_t>(c)] != 0 && k >= 0) solver.setColUpper(k, 0.0);
    }
    for (const int c : fixing.fixed_one) {
      solver.setColLower(state.to_core[static_cast<std::size_t>(c)], 1.0);
    }
  }
  if (!fixing.fixed.empty() || !cuts.empty()) solver.resolve();
  return {kept, elements};
}

void drop_fixed_columns(OsiClpSolverInterface& solver, SearchState& state,
                        const std::vector<std::uint8_t>& fixed) {
  // CBC's per-node work scales with the columns.
  std::vector<int> del;
  std::vector<int> kept;
  for (int k = 0; k < state.lp_columns(); ++k) {
    const int c = state.core[static_cast<std::size_t>(k)];
    if (fixed[static_cast<std::size_t>(c)] != 0) {
      del.push_back(k);
      state.to_core[static_cast<std::size_t>(c)] = -1;
    } else {
      state.to_core[static_cast<std::size_t>(c)] = static_cast<int>(kept.size());
      kept.push_back(c);
    }
  }
  state.core = std::move(kept);
  solver.deleteCols(static_cast<int>(del.size()), del.data());
  for (int k = 0; k < state.lp_columns(); ++k) solver.setInteger(k);
  solver.resolve();
}

}  // namespace auvplan::exact
