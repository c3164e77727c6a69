// Google Benchmark of a branch-and-cut node's LP re-solve, as the lean tree does it: one
// column fixed at 0 or 1, re-solved from the basis the LP holds, then freed again. The LP
// is the root LP (model rows and root cuts) of a sparse paper-style mission the size of a
// tour-merging union: 50 waypoints, about 150 edges. DenseLp (the lean tree's) against
// CLP's resolve() (docs/planner-exact.md, "The lean tree").
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <OsiClpSolverInterface.hpp>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"
#include "planners/exact/dense_lp.hpp"
#include "planners/exact/op_model.hpp"
#include "planners/exact/search_state.hpp"
#include "planners/exact/separation.hpp"

namespace {

using namespace auvplan;
using namespace auvplan::exact;

Mission union_like_mission(std::uint64_t seed) {
  Rng rng(seed);
  MissionSpec s;
  s.source = "bench";
  s.name = "union-like";
  s.speed = 3.0;
  s.time_available = 25200.0;
  const int n = 50;
  for (int i = 0; i < n; ++i) {
    WaypointSpec w;
    w.id = fmt::format("{}", i + 1);
    w.x = rng.uniform(0.0, 10000.0);
    w.y = rng.uniform(0.0, 10000.0);
    w.z = rng.uniform(0.0, 100.0);
    s.waypoints.push_back(w);
  }
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      // A chain through every waypoint (so that routes exist) plus ~10 % of the other pairs.
      if (b != a + 1 && !rng.chance(0.1)) continue;
      TaskSpec t;
      t.id = fmt::format("t{}", ++k);
      t.priority = static_cast<double>(rng.between(1, 10));
      t.risk = static_cast<double>(rng.between(1, 5));
      t.duration = rng.uniform(60.0, 600.0);
      s.edges.push_back({fmt::format("{}", a + 1), fmt::format("{}", b + 1), t});
    }
  }
  s.start = std::string("1");
  s.destination = fmt::format("{}", n);
  return Mission(std::move(s));
}

// The root LP: the model's rows and the cuts of the root's cutting-plane loop.
struct RootLp {
  Mission mission = union_like_mission(8);
  OpModel model{mission};
  OsiClpSolverInterface clp;
  std::vector<SparseRow> rows;
  std::vector<int> fractional;

  RootLp() {
    const auto& cols = model.columns();
    std::vector<double> obj, lb, ub;
    for (const Column& c : cols) {
      obj.push_back(-c.weight);
      lb.push_back(c.lb);
      ub.push_back(c.ub);
    }
    CoinPackedMatrix empty(false, 0, 0);
    empty.setDimensions(0, static_cast<int>(cols.size()));
    clp.messageHandler()->setLogLevel(0);
    clp.loadProblem(empty, lb.data(), ub.data(), obj.data(), nullptr, nullptr);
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
    const auto& cols = model.columns();
    std::vector<double> obj, lb, ub;
    for (const Column& c : cols) {
      obj.push_back(-c.weight);
      lb.push_back(c.lb);
      ub.push_back(c.ub);
    }
    auto lp = std::make_unique<DenseLp>(obj, lb, ub);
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
