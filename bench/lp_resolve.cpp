// Google Benchmark of a branch-and-cut node's LP re-solve, as the own tree does it: one
// column fixed at 0 or 1, re-solved from the basis the LP holds, then freed again. The LP
// is the root LP (model rows and root cuts) of a sparse paper-style mission the size of a
// tour-merging union: 50 waypoints, about 150 edges. DenseLp (the own tree's) against
// CLP's resolve() (docs/planner-exact.md).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <OsiClpSolverInterface.hpp>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "paper_missions.hpp"
#include "planners/exact/dense_lp.hpp"
#include "planners/exact/op_model.hpp"
#include "planners/exact/search_state.hpp"
#include "planners/exact/separation.hpp"

namespace {

using namespace auvplan;
using namespace auvplan::exact;

// The root LP: the model's rows and the cuts of the root's cutting-plane loop.
struct RootLp {
  // A chain through every waypoint plus ~10 % of the other pairs: about 150 edges.
  Mission mission = bench::paper_mission(50, 8, 0.1, true);
  OpModel model{mission};
  OsiClpSolverInterface clp;
  std::vector<SparseRow> rows;
  std::vector<int> fractional;

  // The LP's columns: minimised cost (minus the weight) and bounds.
  std::vector<double> cost, lower, upper;

  RootLp() {
    for (const Column& c : model.columns()) {
      cost.push_back(-c.weight);
      lower.push_back(c.lb);
      upper.push_back(c.ub);
    }
    CoinPackedMatrix empty(false, 0, 0);
    empty.setDimensions(0, static_cast<int>(cost.size()));
    clp.messageHandler()->setLogLevel(0);
    clp.loadProblem(empty, lower.data(), upper.data(), cost.data(), nullptr, nullptr);
    rows = model.rows();
    add_rows(clp, rows);
    clp.initialSolve();
    Separator separator(model);
    for (int round = 0; round < 50 && clp.isProvenOptimal(); ++round) {
      std::vector<SparseRow> cuts;
      if (separator.separate(clp.getColSolution(), cuts) == 0) break;
      add_rows(clp, cuts);
      rows.insert(rows.end(), cuts.begin(), cuts.end());
      clp.resolve();
    }
    const double* x = clp.getColSolution();
    for (int j = 0; j < clp.getNumCols(); ++j) {
      if (x[j] > 1e-6 && x[j] < 1.0 - 1e-6) fractional.push_back(j);
    }
  }

  std::unique_ptr<DenseLp> dense() const {
    auto lp = std::make_unique<DenseLp>(cost, lower, upper);
    lp->add_rows(rows);
    lp->solve(100000);
    return lp;
  }
};

const RootLp& root() {
  static const RootLp lp;
  return lp;
}

void BM_ClpResolve(benchmark::State& state) {
  OsiClpSolverInterface clp(root().clp);
  clp.resolve();
  const std::vector<int>& frac = root().fractional;
  std::size_t k = 0;
  for (auto _ : state) {
    const int j = frac[k % frac.size()];
    const double v = (k / frac.size()) % 2 == 0 ? 0.0 : 1.0;
    clp.setColBounds(j, v, v);
    clp.resolve();
    benchmark::DoNotOptimize(clp.getObjValue());
    clp.setColBounds(j, 0.0, 1.0);
    ++k;
  }
  state.counters["rows"] = clp.getNumRows();
  state.counters["fractional"] = static_cast<double>(frac.size());
}
BENCHMARK(BM_ClpResolve);

void BM_DenseResolve(benchmark::State& state) {
  const std::unique_ptr<DenseLp> lp = root().dense();
  const std::vector<int>& frac = root().fractional;
  std::size_t k = 0;
  const std::int64_t start = lp->iterations();
  for (auto _ : state) {
    const int j = frac[k % frac.size()];
    const double v = (k / frac.size()) % 2 == 0 ? 0.0 : 1.0;
    lp->set_column_bounds(j, v, v);
    benchmark::DoNotOptimize(lp->solve(100000));
    lp->set_column_bounds(j, 0.0, 1.0);
    ++k;
  }
  state.counters["rows"] = lp->rows();
  state.counters["pivots_per_solve"] =
      benchmark::Counter(static_cast<double>(lp->iterations() - start) / static_cast<double>(k));
}
BENCHMARK(BM_DenseResolve);

}  // namespace

BENCHMARK_MAIN();
