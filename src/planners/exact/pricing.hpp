#pragma once
// Column pricing for a root LP that starts on a core of the model's edges (tour merging's
// union of good routes, docs/planner-exact.md): the reduced cost of every edge outside the
// core from the LP's row duals (the cut rows' coefficients read from the separator's
// records), and the edges that join the LP when they would improve it or cannot be fixed.
// An edge joins or stays out whole: its travel columns (both directions) and its task column.

#include <OsiClpSolverInterface.hpp>
#include <cstdint>
#include <vector>

#include "dense_lp.hpp"
#include "op_model.hpp"
#include "search_state.hpp"
#include "separation.hpp"

namespace auvplan::exact {

class CorePricing {
 public:
  /// The core: every node column, and every column of each pair with a column in `start`
  /// (a mask over the model's columns).
  CorePricing(const OpModel& model, const std::vector<std::uint8_t>& start);

  /// The model's columns in the core: ascending at first, then in the order they joined.
  const std::vector<int>& core() const noexcept { return core_; }
  /// 1 for the columns outside the core (the separator leaves them out of its cuts).
  const std::vector<std::uint8_t>& outside() const noexcept { return outside_; }
  /// Whether every pair is in the core.
  bool complete() const noexcept { return pairs_outside_ == 0; }

  /// Prices the pairs outside the core at the LP's row duals `duals` (CLP's: the model's
  /// rows first, then one row per entry of `cut_tags`, the separator's tags of the cuts).
  /// Reduced costs are CLP's (it minimises -weight): negative improves the LP.
  void price(const double* duals, const std::vector<int>& cut_tags, const Separator& separator);
  /// After price(): the least a pair outside adds to the LP's objective when a route uses it
  /// (its cheaper direction, plus its task's reduced cost when that is negative).
  double pair_cost(int pair) const { return pair_cost_[static_cast<std::size_t>(pair)]; }
  /// After price(): how much the pairs outside could raise the LP bound (the sum of their
  /// columns' negative reduced costs), so LP bound + this bounds every route (Lagrangian).
  double bound_gap() const noexcept { return bound_gap_; }
  /// After price(): the pairs outside with pair_cost below `threshold`, the lowest first, at
  /// most `limit` of them.
  std::vector<int> pairs_below(double threshold, std::size_t limit) const;

  /// Moves `pairs` into the core and their columns into the LP (`solver`, whose columns are
  /// `state`'s core, rows as in price()) with their coefficients in every row; updates
  /// `state`'s core map and the separator's columns left out. With `dense` (the same LP on
  /// the dense dual simplex), the columns join it too, in the same order.
  void join(const std::vector<int>& pairs, const std::vector<int>& cut_tags,
            OsiClpSolverInterface& solver, SearchState& state, DenseLp* dense = nullptr);

 private:
  const OpModel& model_;
  std::vector<int> core_;
  std::vector<std::uint8_t> outside_;
  std::size_t pairs_outside_ = 0;
  // The model's rows by column: (row, value) of each column's non-zeros.
  std::vector<std::vector<std::pair<int, double>>> rows_of_;
  std::vector<double> reduced_;    // scratch: reduced costs by model column
  std::vector<double> pair_cost_;  // by pair; +infinity for pairs in the core
  double bound_gap_ = 0.0;
};

}  // namespace auvplan::exact
