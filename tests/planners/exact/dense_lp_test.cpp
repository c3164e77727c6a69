// The dense dual simplex against CLP: the same optimal objective on random bounded LPs of
// every row type, after bound changes, row and column additions re-solved from the basis it
// holds, after removing rows whose activities are basic; its row duals price every column
// to the reduced cost it holds; an infeasible LP is infeasible.
#include "planners/exact/dense_lp.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <ClpSimplex.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"
#include "planners/exact/clp_bridge.hpp"
#include "planners/exact/search_state.hpp"

namespace auvplan {
namespace {

using exact::DenseLp;
using exact::SparseRow;

// A random row over a few of the columns: <=, >=, = or ranged, feasible at a random 0/1-ish
// point so that most LPs have a solution.
SparseRow random_row(Rng& rng, int columns, const std::vector<double>& point) {
  SparseRow row;
  const int size = static_cast<int>(rng.between(2, std::min(columns, 8)));
  for (int k = 0; k < size; ++k) {
    const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(columns)));
    if (std::find(row.idx.begin(), row.idx.end(), j) != row.idx.end()) continue;
    row.idx.push_back(j);
    row.val.push_back(static_cast<double>(rng.between(-3, 4)) + (rng.chance(0.3) ? 0.5 : 0.0));
  }
  double at = 0.0;
  for (std::size_t k = 0; k < row.idx.size(); ++k) {
    at += row.val[k] * point[static_cast<std::size_t>(row.idx[k])];
  }
  switch (rng.below(4)) {
    case 0:
      row.lo = -kInfinity;
      row.hi = at + rng.uniform(0.0, 1.0);
      break;
    case 1:
      row.lo = at - rng.uniform(0.0, 1.0);
      row.hi = kInfinity;
      break;
    case 2:
      row.lo = row.hi = at;
      break;
    default:
      row.lo = at - rng.uniform(0.0, 1.0);
      row.hi = at + rng.uniform(0.0, 1.0);
  }
  return row;
}

void add_rows_to_clp(OsiClpSolverInterface& clp, const std::vector<SparseRow>& rows) {
  exact::add_rows(clp, rows);
}

// The LP min cost x, lower <= x <= upper, `rows`, loaded into CLP and solved from scratch.
void load_and_solve(OsiClpSolverInterface& clp, const std::vector<double>& cost,
                    const std::vector<double>& lower, const std::vector<double>& upper,
                    const std::vector<SparseRow>& rows) {
  clp.messageHandler()->setLogLevel(0);
  // No presolve: CoinUtils' presolve leaks 16 bytes on some of these LPs (LeakSanitizer).
  clp.setHintParam(OsiDoPresolveInInitial, false, OsiHintDo);
  clp.setHintParam(OsiDoPresolveInResolve, false, OsiHintDo);
  CoinPackedMatrix empty(false, 0, 0);
  empty.setDimensions(0, static_cast<int>(cost.size()));
  clp.loadProblem(empty, lower.data(), upper.data(), cost.data(), nullptr, nullptr);
  add_rows_to_clp(clp, rows);
  clp.initialSolve();
}

// CLP's verdict and objective.
bool clp_solve(OsiClpSolverInterface& clp, double& objective) {
  clp.resolve();
  if (!clp.isProvenOptimal()) return false;
  objective = clp.getObjValue();
  return true;
}

void expect_same(DenseLp& dense, OsiClpSolverInterface& clp, const std::string& what) {
  double clp_objective = 0.0;
  const bool clp_optimal = clp_solve(clp, clp_objective);
  const DenseLp::Status status = dense.solve(100000);
  ASSERT_NE(status, DenseLp::Status::Failed) << what;
  ASSERT_EQ(status == DenseLp::Status::Optimal, clp_optimal) << what;
  if (!clp_optimal) return;
  EXPECT_NEAR(dense.objective(), clp_objective, 1e-6 * (1.0 + std::abs(clp_objective))) << what;
  // The row duals price the columns as CLP's would: each column's reduced cost, cost minus
  // its entries times the duals, is the one the LP holds (the sign its bound asks for).
  std::vector<double> duals(static_cast<std::size_t>(dense.rows()));
  for (int r = 0; r < dense.rows(); ++r) duals[static_cast<std::size_t>(r)] = dense.row_dual(r);
  const CoinPackedMatrix* by_column = clp.getMatrixByCol();
  for (int j = 0; j < dense.columns(); ++j) {
    const CoinShallowPackedVector v = by_column->getVector(j);
    double d = clp.getObjCoefficients()[j];
    for (int k = 0; k < v.getNumElements(); ++k) {
      d -= v.getElements()[k] * duals[static_cast<std::size_t>(v.getIndices()[k])];
    }
    EXPECT_NEAR(d, dense.reduced_costs()[j], 1e-6 * (1.0 + std::abs(d))) << what << " column " << j;
  }
  // The solution is feasible for the rows and bounds.
  for (int j = 0; j < dense.columns(); ++j) {
    EXPECT_GE(dense.solution()[j], dense.column_lower(j) - 1e-7) << what;
    EXPECT_LE(dense.solution()[j], dense.column_upper(j) + 1e-7) << what;
  }
  const CoinPackedMatrix* rows = clp.getMatrixByRow();
  for (int r = 0; r < clp.getNumRows(); ++r) {
    const CoinShallowPackedVector v = rows->getVector(r);
    double a = 0.0;
    for (int k = 0; k < v.getNumElements(); ++k) {
      a += v.getElements()[k] * dense.solution()[v.getIndices()[k]];
    }
    EXPECT_NEAR(a, dense.row_activity(r), 1e-6) << what;
    EXPECT_GE(a, clp.getRowLower()[r] - 1e-6) << what << " row " << r;
    EXPECT_LE(a, clp.getRowUpper()[r] + 1e-6) << what << " row " << r;
  }
}

TEST(DenseLp, MatchesClpOnRandomBoundedLps) {
  int optimal = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    int n = static_cast<int>(rng.between(3, 40));
    const int m = static_cast<int>(rng.between(1, 30));
    std::vector<double> cost(static_cast<std::size_t>(n)), lower(cost.size(), 0.0),
        upper(cost.size(), 1.0), point(cost.size());
    for (std::size_t j = 0; j < cost.size(); ++j) {
      cost[j] = rng.uniform(-5.0, 3.0);
      if (rng.chance(0.2)) upper[j] = 2.0;
      point[j] = rng.chance(0.5) ? upper[j] : 0.0;
    }
    std::vector<SparseRow> rows;
    for (int r = 0; r < m; ++r) rows.push_back(random_row(rng, n, point));

    DenseLp dense(cost, lower, upper);
    dense.add_rows(rows);
    OsiClpSolverInterface clp;
    load_and_solve(clp, cost, lower, upper, rows);
    const std::string what = fmt::format("seed {} ({} x {})", seed, m, n);
    expect_same(dense, clp, what);
    if (clp.isProvenOptimal()) ++optimal;

    // A branch-and-bound's changes (and a pricing's new columns), each re-solved from the
    // basis the LP holds.
    for (int step = 0; step < 12; ++step) {
      const auto kind = rng.below(4);
      if (kind == 0) {
        const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
        const double v = rng.chance(0.5) ? 0.0 : upper[static_cast<std::size_t>(j)];
        const bool fix = rng.chance(0.7);
        dense.set_column_bounds(j, fix ? v : 0.0, fix ? v : upper[static_cast<std::size_t>(j)]);
        clp.setColBounds(j, fix ? v : 0.0, fix ? v : upper[static_cast<std::size_t>(j)]);
      } else if (kind == 1) {
        const std::vector<SparseRow> more{random_row(rng, n, point)};
        dense.add_rows(more);
        add_rows_to_clp(clp, more);
      } else if (kind == 3) {
        // A column over a few of the rows, at 0 in `point` so that later rows stay feasible.
        DenseLp::NewColumn column;
        column.cost = rng.uniform(-5.0, 3.0);
        column.upper = rng.chance(0.2) ? 2.0 : 1.0;
        std::vector<int> rows_of;
        std::vector<double> values;
        for (int r = 0; r < dense.rows(); ++r) {
          if (!rng.chance(0.3)) continue;
          const double a = static_cast<double>(rng.between(-3, 4)) + 0.5;
          column.entries.emplace_back(r, a);
          rows_of.push_back(r);
          values.push_back(a);
        }
        dense.add_columns({column});
        clp.addCol(static_cast<int>(rows_of.size()), rows_of.data(), values.data(), 0.0,
                   column.upper, column.cost);
        upper.push_back(column.upper);
        point.push_back(0.0);
        ++n;
      } else if (dense.solve(100000) == DenseLp::Status::Optimal) {
        std::vector<int> basic;
        for (int r = 0; r < dense.rows(); ++r) {
          if (dense.row_basic(r) && rng.chance(0.3)) basic.push_back(r);
        }
        ASSERT_TRUE(dense.delete_rows(basic));
        clp.deleteRows(static_cast<int>(basic.size()), basic.data());
      }
      expect_same(dense, clp, fmt::format("{} step {}", what, step));
    }
  }
  EXPECT_GT(optimal, 30);  // most random LPs must have a solution
}

TEST(ClpBridge, BasesCrossBothWaysWithoutAPivot) {
  // CLP's optimal LP copied to the dense LP is optimal there at once; rows added to both
  // and solved by the dense LP, CLP re-solves from its basis without a pivot (the root's
  // cut loop hands over so).
  int crossed = 0;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    Rng rng(seed);
    const int n = static_cast<int>(rng.between(4, 30));
    std::vector<double> cost(static_cast<std::size_t>(n)), lower(cost.size(), 0.0),
        upper(cost.size(), 1.0), point(cost.size());
    for (std::size_t j = 0; j < cost.size(); ++j) {
      cost[j] = rng.uniform(-5.0, 3.0);
      point[j] = rng.chance(0.5) ? 1.0 : 0.0;
    }
    std::vector<SparseRow> rows;
    for (int r = 0; r < 10; ++r) rows.push_back(random_row(rng, n, point));
    OsiClpSolverInterface clp;
    load_and_solve(clp, cost, lower, upper, rows);
    if (!clp.isProvenOptimal()) continue;
    const std::unique_ptr<DenseLp> dense = exact::dense_copy(clp);
    ASSERT_NE(dense, nullptr) << "seed " << seed;
    const std::int64_t before = dense->iterations();
    ASSERT_EQ(dense->solve(1000), DenseLp::Status::Optimal) << "seed " << seed;
    EXPECT_EQ(dense->iterations(), before) << "seed " << seed << ": CLP's optimum was not";
    EXPECT_NEAR(dense->objective(), clp.getObjValue(), 1e-7) << "seed " << seed;
    std::vector<SparseRow> more;
    for (int r = 0; r < 4; ++r) more.push_back(random_row(rng, n, point));
    dense->add_rows(more);
    if (dense->solve(100000) != DenseLp::Status::Optimal) continue;
    add_rows_to_clp(clp, more);
    exact::copy_basis(*dense, clp);
    clp.resolve();
    ASSERT_TRUE(clp.isProvenOptimal()) << "seed " << seed;
    EXPECT_EQ(clp.getIterationCount(), 0) << "seed " << seed;
    EXPECT_NEAR(clp.getObjValue(), dense->objective(), 1e-7) << "seed " << seed;
    ++crossed;
  }
  EXPECT_GT(crossed, 15);
}

TEST(DenseLp, InfeasibleRowsAreInfeasible) {
  // x0 + x1 >= 3 with both in [0, 1].
  DenseLp dense({1.0, 1.0}, {0.0, 0.0}, {1.0, 1.0});
  SparseRow row;
  row.idx = {0, 1};
  row.val = {1.0, 1.0};
  row.lo = 3.0;
  row.hi = kInfinity;
  dense.add_rows({row});
  EXPECT_EQ(dense.solve(1000), DenseLp::Status::Infeasible);
  // Relaxing it to >= 1.5 makes it feasible, optimum 1.5.
  DenseLp relaxed({1.0, 1.0}, {0.0, 0.0}, {1.0, 1.0});
  row.lo = 1.5;
  relaxed.add_rows({row});
  ASSERT_EQ(relaxed.solve(1000), DenseLp::Status::Optimal);
  EXPECT_NEAR(relaxed.objective(), 1.5, 1e-9);
}

TEST(DenseLp, NonbasicRowsAreNotRemoved) {
  // min -x0 - x1, x0 + x1 <= 1: the row is tight at the optimum (its activity nonbasic).
  DenseLp dense({-1.0, -2.0}, {0.0, 0.0}, {1.0, 1.0});
  SparseRow row;
  row.idx = {0, 1};
  row.val = {1.0, 1.0};
  row.lo = -kInfinity;
  row.hi = 1.0;
  dense.add_rows({row});
  ASSERT_EQ(dense.solve(1000), DenseLp::Status::Optimal);
  EXPECT_NEAR(dense.objective(), -2.0, 1e-9);
  EXPECT_FALSE(dense.row_basic(0));
  EXPECT_FALSE(dense.delete_rows({0}));
  EXPECT_EQ(dense.rows(), 1);
}

TEST(DenseLp, ColumnsNeedFiniteBounds) {
  EXPECT_THROW(DenseLp({1.0}, {0.0}, {kInfinity}), InternalError);
  EXPECT_THROW(DenseLp({1.0}, {-kInfinity}, {1.0}), InternalError);
  EXPECT_THROW(DenseLp({1.0}, {1.0}, {0.0}), InternalError);
  EXPECT_THROW(DenseLp({1.0, 2.0}, {0.0}, {1.0}), InternalError);
}

}  // namespace
}  // namespace auvplan
