#pragma once
// Between CLP's LP and the dense dual simplex (dense_lp.hpp): a copy of CLP's LP with its
// basis, and a dense basis handed back to CLP, so that the root's cut loop and the own
// tree's nodes can run on the dense LP and CLP takes over where it stops.

#include <OsiClpSolverInterface.hpp>
#include <memory>

#include "dense_lp.hpp"

namespace auvplan::exact {

/// CLP's columns, rows and current basis as a DenseLp (the side of each nonbasic variable
/// from CLP's last solution); nullptr when that basis cannot be factorised.
std::unique_ptr<DenseLp> dense_copy(const OsiClpSolverInterface& solver);

/// Sets CLP's basis to the dense LP's (same columns and rows), so that its next resolve()
/// starts where the dense LP ended.
void copy_basis(const DenseLp& lp, OsiClpSolverInterface& solver);

}  // namespace auvplan::exact
