#include "clp_bridge.hpp"

#include <CoinPackedMatrix.hpp>
#include <vector>

namespace auvplan::exact {

std::unique_ptr<DenseLp> dense_copy(const OsiClpSolverInterface& solver) {
  const int n = solver.getNumCols();
  const int m = solver.getNumRows();
  const double* obj = solver.getObjCoefficients();
  const double* cl = solver.getColLower();
  const double* cu = solver.getColUpper();
  auto lp =
      std::make_unique<DenseLp>(std::vector<double>(obj, obj + n), std::vector<double>(cl, cl + n),
                                std::vector<double>(cu, cu + n));
  const CoinPackedMatrix* by_row = solver.getMatrixByRow();
  const double* rl = solver.getRowLower();
  const double* ru = solver.getRowUpper();
  std::vector<SparseRow> rows(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) {
    const CoinShallowPackedVector v = by_row->getVector(r);
    SparseRow& row = rows[static_cast<std::size_t>(r)];
    row.idx.assign(v.getIndices(), v.getIndices() + v.getNumElements());
    row.val.assign(v.getElements(), v.getElements() + v.getNumElements());
    row.lo = rl[r] <= -COIN_DBL_MAX ? -kInfinity : rl[r];
    row.hi = ru[r] >= COIN_DBL_MAX ? kInfinity : ru[r];
  }
  lp->add_rows(rows);
  std::vector<int> cstat(static_cast<std::size_t>(n)), rstat(static_cast<std::size_t>(m));
  solver.getBasisStatus(cstat.data(), rstat.data());
  const double* x = solver.getColSolution();
  const double* act = solver.getRowActivity();
  auto place = [](int status, double value, double upper) {
    if (status == 1) return DenseLp::Place::Basic;
    return value >= upper - 1e-9 ? DenseLp::Place::AtUpper : DenseLp::Place::AtLower;
  };
  std::vector<DenseLp::Place> cp(static_cast<std::size_t>(n)), rp(static_cast<std::size_t>(m));
  for (int j = 0; j < n; ++j) {
    cp[static_cast<std::size_t>(j)] = place(cstat[static_cast<std::size_t>(j)], x[j], cu[j]);
  }
  for (int r = 0; r < m; ++r) {
    rp[static_cast<std::size_t>(r)] = place(rstat[static_cast<std::size_t>(r)], act[r], ru[r]);
  }
  if (!lp->set_basis(cp, rp)) return nullptr;
  return lp;
}

void copy_basis(const DenseLp& lp, OsiClpSolverInterface& solver) {
  // Osi's codes: 1 basic, 2 at the upper bound, 3 at the lower (for rows: of the activity).
  auto code = [](DenseLp::Place p) {
    return p == DenseLp::Place::Basic ? 1 : (p == DenseLp::Place::AtUpper ? 2 : 3);
  };
  std::vector<int> cstat(static_cast<std::size_t>(lp.columns()));
  std::vector<int> rstat(static_cast<std::size_t>(lp.rows()));
  for (int j = 0; j < lp.columns(); ++j) cstat[static_cast<std::size_t>(j)] = code(lp.place(j));
  for (int r = 0; r < lp.rows(); ++r) {
    rstat[static_cast<std::size_t>(r)] = code(lp.place(lp.columns() + r));
  }
  solver.setBasisStatus(cstat.data(), rstat.data());
}

}  // namespace auvplan::exact
