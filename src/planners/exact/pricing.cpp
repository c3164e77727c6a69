#include "pricing.hpp"

#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace auvplan::exact {
namespace {

// The columns of a pair: its travel columns and its task column (-1 where absent).
std::array<int, 3> pair_columns(const Pair& p) { return {p.travel[0], p.travel[1], p.task}; }

}  // namespace

CorePricing::CorePricing(const OpModel& model, const std::vector<std::uint8_t>& start)
    : model_(model) {
  const auto& cols = model.columns();
  const auto& pairs = model.pairs();
  outside_.assign(cols.size(), 0);
  for (const Pair& p : pairs) {
    bool in = false;
    for (const int c : pair_columns(p)) {
      in = in || (c >= 0 && static_cast<std::size_t>(c) < start.size() &&
                  start[static_cast<std::size_t>(c)] != 0);
    }
    if (in) continue;
    ++pairs_outside_;
    for (const int c : pair_columns(p)) {
      if (c >= 0) outside_[static_cast<std::size_t>(c)] = 1;
    }
  }
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (outside_[c] == 0) core_.push_back(static_cast<int>(c));
  }
  rows_of_.resize(cols.size());
  const auto& rows = model.rows();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t j = 0; j < rows[r].idx.size(); ++j) {
      rows_of_[static_cast<std::size_t>(rows[r].idx[j])].emplace_back(static_cast<int>(r),
                                                                      rows[r].val[j]);
    }
  }
  pair_cost_.assign(pairs.size(), kInfinity);
}

void CorePricing::price(const double* duals, const std::vector<int>& cut_tags,
                        const Separator& separator) {
  const auto& cols = model_.columns();
  const auto model_rows = static_cast<int>(model_.rows().size());
  reduced_.assign(cols.size(), 0.0);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (outside_[c] == 0) continue;
    double d = -cols[c].weight;
    for (const auto& [r, v] : rows_of_[c]) d -= duals[r] * v;
    reduced_[c] = d;
  }
  // The cut rows: minus each dual times the column's coefficient in the row as written.
  std::vector<double> cut_part(cols.size(), 0.0);
  for (std::size_t k = 0; k < cut_tags.size(); ++k) {
    separator.add_dual(cut_tags[k], duals[model_rows + static_cast<int>(k)], cut_part);
  }
  bound_gap_ = 0.0;
  const auto& pairs = model_.pairs();
  for (std::size_t pi = 0; pi < pairs.size(); ++pi) {
    const Pair& p = pairs[pi];
    const int first = p.travel[0] >= 0 ? p.travel[0] : p.travel[1];
    if (first < 0 || outside_[static_cast<std::size_t>(first)] == 0) {
      pair_cost_[pi] = kInfinity;
      continue;
    }
    double travel = kInfinity;
    for (const int c : p.travel) {
      if (c < 0) continue;
      const auto u = static_cast<std::size_t>(c);
      reduced_[u] -= cut_part[u];
      travel = std::min(travel, reduced_[u]);
      bound_gap_ += std::max(0.0, -reduced_[u]) * cols[u].ub;
    }
    double task = 0.0;
    if (p.task >= 0) {
      const auto u = static_cast<std::size_t>(p.task);
      task = std::min(0.0, reduced_[u]);
      bound_gap_ -= task * cols[u].ub;
    }
    pair_cost_[pi] = travel + task;
  }
}

std::vector<int> CorePricing::pairs_below(double threshold, std::size_t limit) const {
  std::vector<std::pair<double, int>> below;
  for (std::size_t pi = 0; pi < pair_cost_.size(); ++pi) {
    if (pair_cost_[pi] < threshold) below.emplace_back(pair_cost_[pi], static_cast<int>(pi));
  }
  const std::size_t k = std::min(limit, below.size());
  std::partial_sort(below.begin(), below.begin() + static_cast<std::ptrdiff_t>(k), below.end());
  std::vector<int> out(k);
  for (std::size_t j = 0; j < k; ++j) out[j] = below[j].second;
  return out;
}

void CorePricing::join(const std::vector<int>& pairs, const std::vector<int>& cut_tags,
                       OsiClpSolverInterface& solver, SearchState& state, DenseLp* dense) {
  if (pairs.empty()) return;
  const auto& cols = model_.columns();
  const auto model_rows = static_cast<int>(model_.rows().size());
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> rows;
  std::vector<double> values, lo, hi, obj;
  std::vector<int> added;
  std::vector<DenseLp::NewColumn> dense_columns;
  for (const int pi : pairs) {
    const Pair& p = model_.pairs()[static_cast<std::size_t>(pi)];
    for (const int c : pair_columns(p)) {
      if (c < 0 || outside_[static_cast<std::size_t>(c)] == 0) continue;
      const auto u = static_cast<std::size_t>(c);
      for (const auto& [r, v] : rows_of_[u]) {
        rows.push_back(r);
        values.push_back(v);
      }
      for (std::size_t k = 0; k < cut_tags.size(); ++k) {
        const double a = state.separator.coefficient(cut_tags[k], c);
        if (a == 0.0) continue;
        rows.push_back(model_rows + static_cast<int>(k));
        values.push_back(a);
      }
      if (dense != nullptr) {
        DenseLp::NewColumn& d = dense_columns.emplace_back();
        d.cost = -cols[u].weight;
        d.lower = cols[u].lb;
        d.upper = cols[u].ub;
        for (std::size_t e = static_cast<std::size_t>(starts.back()); e < rows.size(); ++e) {
          d.entries.emplace_back(rows[e], values[e]);
        }
      }
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      lo.push_back(cols[u].lb);
      hi.push_back(cols[u].ub);
      obj.push_back(-cols[u].weight);
      outside_[u] = 0;
      added.push_back(c);
    }
    pair_cost_[static_cast<std::size_t>(pi)] = kInfinity;
    --pairs_outside_;
  }
  const int first = solver.getNumCols();
  solver.addCols(static_cast<int>(added.size()), starts.data(), rows.data(), values.data(),
                 lo.data(), hi.data(), obj.data());
  if (dense != nullptr) dense->add_columns(dense_columns);
  for (std::size_t k = 0; k < added.size(); ++k) {
    const int lp = first + static_cast<int>(k);
    solver.setInteger(lp);
    state.to_core[static_cast<std::size_t>(added[k])] = lp;
    state.core.push_back(added[k]);
    core_.push_back(added[k]);
  }
  state.separator.set_fixed(outside_);
}

}  // namespace auvplan::exact
