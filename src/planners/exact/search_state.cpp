#include "search_state.hpp"

#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <cmath>

namespace auvplan::exact {

void add_rows(OsiClpSolverInterface& solver, const std::vector<SparseRow>& rows) {
  if (rows.empty()) return;
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> columns;
  std::vector<double> elements, lo, hi;
  starts.reserve(rows.size() + 1);
  lo.reserve(rows.size());
  hi.reserve(rows.size());
  for (const SparseRow& r : rows) {
    columns.insert(columns.end(), r.idx.begin(), r.idx.end());
    elements.insert(elements.end(), r.val.begin(), r.val.end());
    starts.push_back(static_cast<CoinBigIndex>(columns.size()));
    lo.push_back(std::isinf(r.lo) ? -COIN_DBL_MAX : r.lo);
    hi.push_back(std::isinf(r.hi) ? COIN_DBL_MAX : r.hi);
  }
  solver.addRows(static_cast<int>(rows.size()), starts.data(), columns.data(), elements.data(),
                 lo.data(), hi.data());
}

std::vector<std::uint8_t> SearchState::core_edges() const {
  std::vector<std::uint8_t> mask(model->mission().edges().size(), 0);
  for (const int c : core) {
    const Column& column = model->columns()[static_cast<std::size_t>(c)];
    if (column.kind == ColumnKind::Node) continue;
    mask[static_cast<std::size_t>(model->pairs()[static_cast<std::size_t>(column.pair)].edge)] = 1;
  }
  if (std::all_of(mask.begin(), mask.end(), [](std::uint8_t f) { return f != 0; })) return {};
  return mask;
}

}  // namespace auvplan::exact
