#pragma once
// The root of the branch-and-cut over an OpModel, the stage before either tree: the LP (on
// a start core when one is given), its cutting-plane loop on CLP or on the dense dual
// simplex, the pricing of the columns outside the core, and the fixings by the root's
// reduced costs. CBC's tree and the own tree (cbc_search.cpp) start from the LP it leaves.

#include <OsiClpSolverInterface.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "auvplan/planners/exact/exact_planner.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "dense_lp.hpp"
#include "op_model.hpp"
#include "pricing.hpp"
#include "search_state.hpp"

namespace auvplan::exact {

/// The root LP and its cutting-plane loop. The LP's rows from the model's on are the root
/// cuts, in order: cut k is row first_cut() + k of the LP.
class RootLoop {
 public:
  /// The LP of `model` in `state`'s core: with a `start_core` (a mask over the model's
  /// columns; empty: all) the LP starts on its columns and run() prices the others in
  /// (pricing.hpp), the separator writing its cuts on the core until then.
  RootLoop(const OpModel& model, SearchState& state, const ExactParams& params,
           const StopCondition& stop, const std::vector<std::uint8_t>& start_core);

  OsiClpSolverInterface& solver() noexcept { return solver_; }
  /// Solves the LP before any cut; its bound on the weight (-infinity when not optimal).
  double solve_first();
  /// The cut loop, then, with a start core, pricing rounds each followed by the cut loop
  /// until no column outside would raise the LP (priced()) or the clock stops it. Returns
  /// whether the loop ended by itself (false: stopped, and an interrupted loop may leave an
  /// integral non-route LP). The LP is CLP's afterwards.
  bool run();
  /// Separates and re-solves on CLP until no cut is violated (true) or the clock stops it
  /// (false), with the root cuts it adds not recorded (after the fixings).
  bool cut_again() { return cut_loop(nullptr, false); }

  /// With a start core: its pricing (nullopt when the start core was every column).
  std::optional<CorePricing>& pricing() noexcept { return pricing_; }
  /// Whether the LP is the whole model's (no start core, or pricing ended).
  bool priced() const noexcept { return priced_; }
  /// With a start core: a bound on every route of the model (Lagrangian).
  double priced_bound() const noexcept { return priced_bound_; }
  /// The root cuts in the LP, in order (their rows written on the model's columns).
  std::vector<SparseRow>& cuts() noexcept { return cuts_; }
  /// The separator's tags of the root cuts (pricing.hpp).
  std::vector<int> cut_tags() const;
  int first_cut() const noexcept { return first_cut_; }

  struct CutState {
    bool tight = false;     ///< at one of its bounds in the current LP solution
    bool has_dual = false;  ///< a dual value of at least kZeroDual
  };
  /// Root cut k (`row` its row) in the current LP solution.
  CutState cut_state(std::size_t k, const SparseRow& row) const;

  std::int64_t rounds() const noexcept { return rounds_; }  ///< LP solves of the loop
  std::int64_t priced_pairs() const noexcept { return priced_pairs_; }

 private:
  bool cut_loop(std::vector<SparseRow>* keep, bool stay);
  std::optional<bool> dense_cut_loop(std::vector<SparseRow>& keep, bool stay);
  bool price_round();
  void purge_slack_cuts(std::vector<SparseRow>& kept);
  void flush_rows();
  void hand_over();
  SparseRow lp_row(const SparseRow& r) const;
  bool lp_rows_aligned() const;

  const OpModel& model_;
  SearchState& state_;
  const ExactParams& params_;
  const StopCondition& stop_;
  std::optional<CorePricing> pricing_;
  OsiClpSolverInterface solver_;
  int first_cut_ = 0;
  std::vector<SparseRow> cuts_;     // every root cut added to the LP, in order
  std::vector<SparseRow> scratch_;  // a round's cuts
  std::vector<double> full_x_;      // the LP's solution expanded to the model's columns
  // The same loop on the dense dual simplex while the LP is small: `dense_` while it runs,
  // `pending_` its rows not yet in CLP's LP.
  std::unique_ptr<DenseLp> dense_;
  std::vector<SparseRow> pending_;
  std::vector<double> dense_duals_;
  bool priced_ = true;
  double priced_bound_ = kInfinity;
  std::int64_t rounds_ = 0;
  std::int64_t priced_pairs_ = 0;
};

/// The columns the root fixes for the trees: at 0 (`fixed`, a mask over the model's
/// columns; empty: none) and at 1 (`fixed_one`).
struct RootFixing {
  std::vector<std::uint8_t> fixed;
  std::vector<int> fixed_one;
  std::int64_t fixed_count = 0;  ///< columns fixed at 0, those left out by pricing included
};

/// After run(): the priced-in columns that may still be in a better route join (none with
/// `core_only`), and the columns whose reduced cost alone takes `root_bound` below the
/// incumbent `warm_weight` + `step` are fixed (with `fix`: params.rc_fixing and a warm
/// route). Adds the pairs that joined to `priced`.
RootFixing fix_at_root(RootLoop& root, SearchState& state, bool fix, double root_bound,
                       double warm_weight, double step, bool core_only, std::int64_t& priced);

/// Keeps only the root cuts with a non-zero dual value at the root LP, in their sparsest
/// form on the columns left, and applies `fixing` to the LP. Returns the cuts kept and
/// their non-zeros.
std::pair<std::int64_t, std::int64_t> keep_binding_cuts(RootLoop& root, SearchState& state,
                                                        const RootFixing& fixing);

/// Drops the columns fixed at 0 from the LP and from `state`'s core.
void drop_fixed_columns(OsiClpSolverInterface& solver, SearchState& state,
                        const std::vector<std::uint8_t>& fixed);

}  // namespace auvplan::exact
