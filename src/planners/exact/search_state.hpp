#pragma once
// What a branch-and-cut over an OpModel keeps while it searches, whichever tree runs it
// (CBC's in cbc_search.cpp, the own one in own_tree.cpp), and the one way rows reach
// the LP.

#include <OsiClpSolverInterface.hpp>
#include <cstdint>
#include <vector>

#include "auvplan/model/route.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "op_model.hpp"
#include "separation.hpp"

namespace auvplan::exact {

/// The state of one branch-and-cut over an OpModel: the separator, the best route so far,
/// counters, and the map between the model's columns and the LP's (the core). CBC's clones
/// of the cut generator, the event handler and the heuristic share it; the own tree
/// (own_tree.hpp) uses it alone.
struct SearchState {
  const OpModel* model = nullptr;
  const StopCondition* stop = nullptr;
  Separator separator;
  std::vector<SparseRow> buffer;
  Route best;
  double best_weight = -kInfinity;
  std::int64_t cuts = 0;
  std::int64_t rejected = 0;
  std::int64_t node_offset = 0;  // nodes of earlier searches (the iteration limit counts all)
  // LP heuristic throttle: after many calls without a better route it runs at fewer nodes
  // (on the OPLib gen4 set it took 40 % of the time once the warm start was optimal).
  std::int64_t heuristic_ticks = 0;
  std::int64_t heuristic_fails = 0;
  int exact_tree_passes = 0;  // exact blossom separation in a tree node's first passes
  // CBC's LP holds only the core columns (those not fixed at the root): core[k] is the
  // model column of LP column k, to_core the inverse (-1 outside the core).
  std::vector<int> core;
  std::vector<int> to_core;
  std::vector<double> full;  // scratch: an LP vector expanded to the model's columns
  explicit SearchState(const OpModel& m) : model(&m), separator(m) {
    core.resize(m.columns().size());
    for (std::size_t c = 0; c < core.size(); ++c) core[c] = static_cast<int>(c);
    to_core = core;
  }
  // A candidate the guard kills may be a node's integral LP solution, and CBC then fathoms
  // that node (it has nothing to branch on) with its subtree: the search is a proof only if
  // no killed candidate weighs more than the best route (+ step). `killed_bound` is the
  // heaviest killed, `lost_cuts` the cuts that separate them (for the next search's LP).
  double killed_bound = -kInfinity;
  std::vector<SparseRow> lost_cuts;
  int lp_columns() const noexcept { return static_cast<int>(core.size()); }
  // The mission's edges with a column in the core (1; 0 the others; empty when that is
  // every edge): a route through any other edge weighs no more than the incumbent, so the
  // heuristics build routes on these.
  std::vector<std::uint8_t> core_edges() const;
  // A row on the model's columns rewritten on the LP's (columns outside the core dropped:
  // they are zero for the rest of the search).
  void to_lp(SparseRow& r) const {
    std::size_t k = 0;
    for (std::size_t j = 0; j < r.idx.size(); ++j) {
      const int lp = to_core[static_cast<std::size_t>(r.idx[j])];
      if (lp < 0) continue;
      r.idx[k] = lp;
      r.val[k] = r.val[j];
      ++k;
    }
    r.idx.resize(k);
    r.val.resize(k);
  }
  // An LP vector over the core, expanded to the model's columns (zero outside the core).
  const double* expand(const double* x, std::vector<double>& into) const {
    into.assign(to_core.size(), 0.0);
    for (std::size_t k = 0; k < core.size(); ++k) into[static_cast<std::size_t>(core[k])] = x[k];
    return into.data();
  }
};

// Appends the rows to the LP in one call: OsiClp's addRow copies the whole matrix each time,
// which made the root loop of dense graphs quadratic in its cuts (a GSEC on the complete
// G2 graph holds about a thousand non-zeros).
void add_rows(OsiClpSolverInterface& solver, const std::vector<SparseRow>& rows);

}  // namespace auvplan::exact
