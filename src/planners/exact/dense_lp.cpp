// The dense dual simplex (dense_lp.hpp). One file of about 800 lines, above the ~700 the
// project asks, for a stated reason: it is one class whose every part (the edits of rows,
// columns and bounds, the refactorisation, the pivots) works on the same inverse and slots
// through the vector kernels below, which are local to this file; split, they would need a
// header of their own for no reader's gain. No function in it is above ~110 lines.
#include "dense_lp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "auvplan/model/errors.hpp"

namespace auvplan::exact {
namespace {

constexpr double kPrimalTolerance = 1e-7;  // a basic value this far outside a bound is infeasible
constexpr double kDualTolerance = 1e-9;    // a reduced cost this far on the wrong side is one
constexpr double kHarrisTolerance = 1e-7;  // slack of the ratio test's first pass
constexpr double kPivotTolerance = 1e-9;   // the smallest pivot element taken
constexpr double kSingular = 1e-11;        // the smallest pivot of a refactorization
constexpr double kConsistency = 1e-7;      // row and column pivot must agree this well
constexpr int kMinRefactor = 50;           // pivots between refactorizations: 4 m, at least this

// Four doubles in one vector (GCC's vector extension): the loops below keep their partial
// sums in its lanes, where a plain running sum is bound by the latency of its additions and
// strict floating point keeps the compiler from splitting it (a pivot of a G1 union's
// inverse took about twice as long). On x86-64 each hot loop is compiled twice, for AVX2
// (one 256-bit operation a vector) and for the baseline (two SSE2 operations), and the
// loader picks one: both do the same operations in the same order, so every result is the
// same to the bit (no FMA, which would round differently). Not under Address- or
// ThreadSanitizer, whose run-time would start after the loader's choice.
using Quad = double __attribute__((vector_size(32)));

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define AUVPLAN_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AUVPLAN_VECTOR_CLONES
#endif

// No function takes or returns a Quad (that would be ABI-dependent without AVX): the
// loops copy them in and out with memcpy, which compiles to vector loads and stores.
#define AUVPLAN_LOAD(q, p) std::memcpy(&(q), (p), sizeof(Quad))
#define AUVPLAN_STORE(p, q) std::memcpy((p), &(q), sizeof(Quad))

// v -= f * u over m entries, returning the new |v|^2.
AUVPLAN_VECTOR_CLONES
double subtract_scaled(double* __restrict v, double f, const double* __restrict u, std::size_t m) {
  const Quad ff = {f, f, f, f};
  Quad s = {0.0, 0.0, 0.0, 0.0};
  std::size_t c = 0;
  for (; c + 4 <= m; c += 4) {
    Quad a;
    Quad b;
    AUVPLAN_LOAD(a, v + c);
    AUVPLAN_LOAD(b, u + c);
    a -= ff * b;
    AUVPLAN_STORE(v + c, a);
    s += a * a;
  }
  double tail = 0.0;
  for (; c < m; ++c) {
    v[c] -= f * u[c];
    tail += v[c] * v[c];
  }
  // Lanes 0 + 2 and 1 + 3, then the two: the order these sums have always been added in.
  return ((s[0] + s[2]) + (s[1] + s[3])) + tail;
}

AUVPLAN_VECTOR_CLONES
double dot(const double* __restrict a, const double* __restrict b, std::size_t m) {
  Quad s = {0.0, 0.0, 0.0, 0.0};
  std::size_t c = 0;
  for (; c + 4 <= m; c += 4) {
    Quad x;
    Quad y;
    AUVPLAN_LOAD(x, a + c);
    AUVPLAN_LOAD(y, b + c);
    s += x * y;
  }
  double tail = 0.0;
  for (; c < m; ++c) tail += a[c] * b[c];
  // Lanes 0 + 2 and 1 + 3, then the two: the order these sums have always been added in.
  return ((s[0] + s[2]) + (s[1] + s[3])) + tail;
}

}  // namespace

void DenseLp::check_bounds(std::size_t column, double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper) || lower > upper) {
    throw InternalError(fmt::format("DenseLp: column {} has bounds [{}, {}], expected finite",
                                    column, lower, upper));
  }
}

DenseLp::DenseLp(std::vector<double> cost, std::vector<double> lower, std::vector<double> upper)
    : n_(static_cast<int>(cost.size())),
      column_entries_(cost.size()),
      cost_(std::move(cost)),
      lo_(std::move(lower)),
      hi_(std::move(upper)) {
  const auto n = static_cast<std::size_t>(n_);
  x_.assign(n, 0.0);
  d_ = cost_;
  pos_.assign(n, -1);
  at_upper_.assign(n, 0);
  if (lo_.size() != n || hi_.size() != n) throw InternalError("DenseLp: bounds of another size");
  for (std::size_t j = 0; j < n; ++j) {
    check_bounds(j, lo_[j], hi_[j]);
    // Dual feasible with no rows: each column at the bound its cost asks for.
    at_upper_[j] = cost_[j] < 0.0 ? 1 : 0;
    x_[j] = at_upper_[j] != 0 ? hi_[j] : lo_[j];
  }
}

double DenseLp::column_dot(int j, const double* v) const {
  if (j >= n_) return -v[slot_[static_cast<std::size_t>(j - n_)]];
  double s = 0.0;
  for (const auto& [r, a] : column_entries_[static_cast<std::size_t>(j)]) {
    s += a * v[slot_[static_cast<std::size_t>(r)]];
  }
  return s;
}

void DenseLp::ftran(int j, double* out) const {
  const auto m = static_cast<std::size_t>(m_);
  if (j >= n_) {
    const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(j - n_)]);
    for (std::size_t i = 0; i < m; ++i) out[i] = -inverse_[i * stride_ + c];
    return;
  }
  // The column's entries by slot, then one gather a row of the inverse.
  auto& entries = ftran_entries_;
  entries.clear();
  for (const auto& [r, a] : column_entries_[static_cast<std::size_t>(j)]) {
    entries.emplace_back(slot_[static_cast<std::size_t>(r)], a);
  }
  for (std::size_t i = 0; i < m; ++i) {
    const double* row = &inverse_[i * stride_];
    double s = 0.0;
    for (const auto& [t, a] : entries) s += row[t] * a;
    out[i] = s;
  }
}

void DenseLp::swap_slots(int a, int b) {
  if (a == b) return;
  const auto ua = static_cast<std::size_t>(a);
  const auto ub = static_cast<std::size_t>(b);
  for (std::size_t i = 0; i < static_cast<std::size_t>(m_); ++i) {
    std::swap(inverse_[i * stride_ + ua], inverse_[i * stride_ + ub]);
  }
  const int ra = slot_row_[ua];
  const int rb = slot_row_[ub];
  std::swap(slot_row_[ua], slot_row_[ub]);
  slot_[static_cast<std::size_t>(ra)] = b;
  slot_[static_cast<std::size_t>(rb)] = a;
}

void DenseLp::make_active(int row) {
  swap_slots(slot_[static_cast<std::size_t>(row)], active_);
  ++active_;
}

void DenseLp::make_inactive(int row) {
  --active_;
  swap_slots(slot_[static_cast<std::size_t>(row)], active_);
  // Its column is -e_i up to the rounding of the pivot row's scaling: made exact.
  const int i = pos_[static_cast<std::size_t>(n_ + row)];
  for (int k = 0; k < m_; ++k) {
    inverse_[static_cast<std::size_t>(k) * stride_ + static_cast<std::size_t>(active_)] =
        k == i ? -1.0 : 0.0;
  }
}

void DenseLp::move_nonbasic(int j, double to) {
  const double delta = to - x_[static_cast<std::size_t>(j)];
  x_[static_cast<std::size_t>(j)] = to;
  if (delta == 0.0 || m_ == 0) return;
  column_alpha_.resize(static_cast<std::size_t>(m_));
  ftran(j, column_alpha_.data());
  for (int i = 0; i < m_; ++i) {
    x_[static_cast<std::size_t>(basic_[static_cast<std::size_t>(i)])] -=
        delta * column_alpha_[static_cast<std::size_t>(i)];
  }
}

void DenseLp::add_rows(const std::vector<SparseRow>& rows) {
  if (rows.empty()) return;
  apply_pending();
  const int new_m = m_ + static_cast<int>(rows.size());
  if (stride_ < static_cast<std::size_t>(new_m)) {
    const std::size_t stride =
        std::max<std::size_t>(2 * stride_, static_cast<std::size_t>(new_m) + 32);
    // Only the m_ x m_ block is copied (and later read): the rest stays untouched memory.
    decltype(inverse_) grown;
    grown.reserve(stride * stride);
    grown.resize(stride * static_cast<std::size_t>(m_));
    for (std::size_t i = 0; i < static_cast<std::size_t>(m_); ++i) {
      std::copy_n(&inverse_[i * stride_], m_, &grown[i * stride]);
    }
    inverse_ = std::move(grown);
    stride_ = stride;
  }
  inverse_.resize(stride_ * static_cast<std::size_t>(new_m));  // within capacity
  for (const SparseRow& row : rows) {
    const int r = m_;
    const auto ru = static_cast<std::size_t>(r);
    auto& entries = row_entries_.emplace_back();
    double activity = 0.0;
    for (std::size_t k = 0; k < row.idx.size(); ++k) {
      if (row.val[k] == 0.0) continue;
      entries.emplace_back(row.idx[k], row.val[k]);
      column_entries_[static_cast<std::size_t>(row.idx[k])].emplace_back(r, row.val[k]);
      activity += row.val[k] * x_[static_cast<std::size_t>(row.idx[k])];
    }
    // The new inverse row: (a_B B^-1, -1), a_B the row's coefficients on the basic columns.
    double* inv = &inverse_[ru * stride_];
    std::fill_n(inv, r + 1, 0.0);
    for (int i = 0; i < r; ++i) inverse_row(i)[r] = 0.0;  // the new row's column
    for (const auto& [j, a] : entries) {
      const int p = pos_[static_cast<std::size_t>(j)];
      if (p < 0) continue;
      const double* src = inverse_row(p);
      for (int c = 0; c < r; ++c) inv[c] += a * src[c];
    }
    inv[r] = -1.0;
    slot_.push_back(r);
    slot_row_.push_back(r);
    weight_.push_back(dot(inv, inv, ru + 1));
    cost_.push_back(0.0);
    lo_.push_back(row.lo);
    hi_.push_back(row.hi);
    x_.push_back(activity);
    d_.push_back(0.0);
    at_upper_.push_back(0);
    pos_.push_back(r);
    basic_.push_back(n_ + r);
    m_ = r + 1;
  }
}

void DenseLp::add_columns(const std::vector<NewColumn>& columns) {
  if (columns.empty()) return;
  apply_pending();
  const auto n = static_cast<std::size_t>(n_);
  const std::size_t k = columns.size();
  // The row variables move up by k: every array by variable, and the basic ones' indices.
  auto open_gap = [&](auto& by_variable, auto value) {
    by_variable.insert(by_variable.begin() + static_cast<std::ptrdiff_t>(n), k, value);
  };
  open_gap(cost_, 0.0);
  open_gap(lo_, 0.0);
  open_gap(hi_, 0.0);
  open_gap(x_, 0.0);
  open_gap(d_, 0.0);
  open_gap(pos_, -1);
  open_gap(at_upper_, std::uint8_t{0});
  for (int& v : basic_) {
    if (v >= n_) v += static_cast<int>(k);
  }
  n_ += static_cast<int>(k);
  for (std::size_t c = 0; c < k; ++c) {
    const NewColumn& col = columns[c];
    const std::size_t j = n + c;
    check_bounds(j, col.lower, col.upper);
    cost_[j] = col.cost;
    lo_[j] = col.lower;
    hi_[j] = col.upper;
    // A row's dual is its activity's reduced cost (0 when basic).
    double d = col.cost;
    auto& entries = column_entries_.emplace_back();
    for (const auto& [r, a] : col.entries) {
      if (a == 0.0) continue;
      entries.emplace_back(r, a);
      row_entries_[static_cast<std::size_t>(r)].emplace_back(static_cast<int>(j), a);
      d -= a * row_dual(r);
    }
    d_[j] = d;
    at_upper_[j] = d < 0.0 ? 1 : 0;
    x_[j] = at_upper_[j] != 0 ? col.upper : col.lower;
    defer_move(j, x_[j]);  // from 0, as if it had been there
  }
}

bool DenseLp::delete_rows(const std::vector<int>& rows) {
  apply_pending();
  for (const int r : rows) {
    if (!row_basic(r)) return false;
  }
  std::vector<int> new_index(static_cast<std::size_t>(m_), 0);
  for (const int r : rows) new_index[static_cast<std::size_t>(r)] = -1;
  int kept = 0;
  for (int r = 0; r < m_; ++r) {
    if (new_index[static_cast<std::size_t>(r)] == 0)
      new_index[static_cast<std::size_t>(r)] = kept++;
  }
  // The variables: columns, then the kept rows' activities.
  auto var_index = [&](int v) {
    return v < n_ ? v
                  : (new_index[static_cast<std::size_t>(v - n_)] < 0
                         ? -1
                         : n_ + new_index[static_cast<std::size_t>(v - n_)]);
  };
  std::vector<std::vector<std::pair<int, double>>> entries;
  entries.reserve(static_cast<std::size_t>(kept));
  for (int r = 0; r < m_; ++r) {
    if (new_index[static_cast<std::size_t>(r)] >= 0) {
      entries.push_back(std::move(row_entries_[static_cast<std::size_t>(r)]));
    }
  }
  row_entries_ = std::move(entries);
  for (auto& column : column_entries_) column.clear();
  for (std::size_t r = 0; r < row_entries_.size(); ++r) {
    for (const auto& [j, a] : row_entries_[r]) {
      column_entries_[static_cast<std::size_t>(j)].emplace_back(static_cast<int>(r), a);
    }
  }
  auto compact = [&](auto& v) {
    std::size_t w = static_cast<std::size_t>(n_);
    for (int r = 0; r < m_; ++r) {
      if (new_index[static_cast<std::size_t>(r)] >= 0) v[w++] = v[static_cast<std::size_t>(n_ + r)];
    }
    v.resize(w);
  };
  compact(cost_);
  compact(lo_);
  compact(hi_);
  compact(x_);
  compact(d_);
  compact(at_upper_);
  // A removed row's activity is basic with column -e_r, so B is [[B', 0], [b_r, -1]] up to
  // the order of rows and positions, and B'^-1 is B^-1 without that position's row and that
  // constraint's column: no refactorization, and the values and reduced costs stay.
  // The kept constraints keep the order of their slots (the inverse's columns).
  std::vector<int> slot_row;
  std::vector<std::uint8_t> keep_slot(static_cast<std::size_t>(m_), 0);
  for (int t = 0; t < m_; ++t) {
    const int c = new_index[static_cast<std::size_t>(slot_row_[static_cast<std::size_t>(t)])];
    if (c < 0) continue;
    keep_slot[static_cast<std::size_t>(t)] = 1;
    slot_row.push_back(c);
  }
  slot_row_ = std::move(slot_row);
  slot_.assign(slot_row_.size(), 0);
  for (std::size_t t = 0; t < slot_row_.size(); ++t) {
    slot_[static_cast<std::size_t>(slot_row_[t])] = static_cast<int>(t);
  }
  std::vector<int> basic;
  std::vector<double> weight;
  basic.reserve(static_cast<std::size_t>(kept));
  std::size_t w = 0;
  for (std::size_t i = 0; i < basic_.size(); ++i) {
    const int nv = var_index(basic_[i]);
    if (nv < 0) continue;
    basic.push_back(nv);
    weight.push_back(weight_[i]);
    const double* src = &inverse_[i * stride_];
    double* dst = &inverse_[w * stride_];
    std::size_t c2 = 0;
    for (int t = 0; t < m_; ++t) {
      if (keep_slot[static_cast<std::size_t>(t)] != 0) dst[c2++] = src[t];
    }
    ++w;
  }
  basic_ = std::move(basic);
  weight_ = std::move(weight);
  m_ = kept;
  pos_.assign(static_cast<std::size_t>(n_ + m_), -1);
  for (int i = 0; i < m_; ++i)
    pos_[static_cast<std::size_t>(basic_[static_cast<std::size_t>(i)])] = i;
  for (std::size_t i = 0; i < w; ++i) {
    weight_[i] = dot(&inverse_[i * stride_], &inverse_[i * stride_], static_cast<std::size_t>(m_));
  }
  return true;
}

bool DenseLp::set_basis(const std::vector<Place>& columns, const std::vector<Place>& rows) {
  if (columns.size() != static_cast<std::size_t>(n_) ||
      rows.size() != static_cast<std::size_t>(m_)) {
    return false;
  }
  basic_.clear();
  for (int v = 0; v < n_ + m_; ++v) {
    const Place p =
        v < n_ ? columns[static_cast<std::size_t>(v)] : rows[static_cast<std::size_t>(v - n_)];
    const auto vu = static_cast<std::size_t>(v);
    pos_[vu] = -1;
    if (p == Place::Basic) {
      pos_[vu] = static_cast<int>(basic_.size());
      basic_.push_back(v);
      continue;
    }
    at_upper_[vu] = p == Place::AtUpper ? 1 : 0;
    if (at_upper_[vu] != 0 && !std::isfinite(hi_[vu])) at_upper_[vu] = 0;
    if (at_upper_[vu] == 0 && !std::isfinite(lo_[vu])) at_upper_[vu] = 1;
    x_[vu] = at_upper_[vu] != 0 ? hi_[vu] : lo_[vu];
  }
  if (basic_.size() != static_cast<std::size_t>(m_)) return false;
  return refactor();
}

void DenseLp::set_column_bounds(int column, double lower, double upper) {
  const auto j = static_cast<std::size_t>(column);
  lo_[j] = lower;
  hi_[j] = upper;
  if (pos_[j] >= 0) return;  // basic: the next solve sees any infeasibility
  // Nonbasic: the bound its reduced cost asks for (dual feasibility), or the only one. The
  // basic values follow in one product at the next solve (a node changes many bounds).
  at_upper_[j] = lower == upper ? 0 : (d_[j] < 0.0 ? 1 : 0);
  const double to = at_upper_[j] != 0 ? upper : lower;
  const double delta = to - x_[j];
  if (delta == 0.0) return;
  x_[j] = to;
  defer_move(j, delta);
}

void DenseLp::defer_move(std::size_t j, double delta) {
  if (delta == 0.0) return;
  pending_.resize(static_cast<std::size_t>(m_), 0.0);
  for (const auto& [r, a] : column_entries_[j]) {
    pending_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(r)])] += a * delta;
  }
  has_pending_ = true;
}

void DenseLp::apply_pending() {
  if (!has_pending_) return;
  has_pending_ = false;
  const auto m = static_cast<std::size_t>(m_);
  pending_.resize(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    x_[static_cast<std::size_t>(basic_[i])] -= dot(&inverse_[i * stride_], pending_.data(), m);
  }
  std::fill(pending_.begin(), pending_.end(), 0.0);
}

bool DenseLp::refactor() {
  const auto m = static_cast<std::size_t>(m_);
  since_refactor_ = 0;
  has_pending_ = false;  // compute_values() recomputes every basic value
  pending_.assign(m, 0.0);
  if (m == 0) return true;
  if (stride_ < m) {  // set_basis() without rows added first
    stride_ = m + 32;
    inverse_.clear();
    inverse_.reserve(stride_ * stride_);
  }
  inverse_.resize(stride_ * m);
  // The basis in blocks: the k basic columns S and the rows R1 whose activity is nonbasic
  // (as many: the other m - k rows have their activity basic), so that, rows and positions
  // reordered, B = [[A11, 0], [A21, -I]] and B^-1 = [[A11^-1, 0], [A21 A11^-1, -I]]. Only
  // the k x k block A11 is inverted (Gauss-Jordan with partial pivoting): a node LP of a G2
  // union has k ~ 180 of m ~ 270, a third of the work of inverting all of B.
  std::vector<int> structural;  // positions of the basic columns
  std::vector<int> r1_index(m, -1);
  std::vector<int> r1;  // rows whose activity is nonbasic
  for (std::size_t i = 0; i < m; ++i) {
    if (basic_[i] < n_) structural.push_back(static_cast<int>(i));
  }
  for (std::size_t r = 0; r < m; ++r) {
    if (pos_[static_cast<std::size_t>(n_) + r] < 0) {
      r1_index[r] = static_cast<int>(r1.size());
      r1.push_back(static_cast<int>(r));
    }
  }
  const std::size_t k = structural.size();
  if (r1.size() != k) return false;  // not a basis
  // The slots afresh: R1's rows first, in order, then the others.
  active_ = static_cast<int>(k);
  slot_row_.assign(r1.begin(), r1.end());
  for (std::size_t r = 0; r < m; ++r) {
    if (r1_index[r] < 0) slot_row_.push_back(static_cast<int>(r));
  }
  slot_.assign(m, 0);
  for (std::size_t t = 0; t < m; ++t)
    slot_[static_cast<std::size_t>(slot_row_[t])] = static_cast<int>(t);
  std::vector<double>& a11 = a11_;
  std::vector<double>& inv = a11_inverse_;
  a11.assign(k * k, 0.0);
  inv.assign(k * k, 0.0);
  for (std::size_t p = 0; p < k; ++p) {
    const auto column = static_cast<std::size_t>(basic_[static_cast<std::size_t>(structural[p])]);
    for (const auto& [r, a] : column_entries_[column]) {
      const int q = r1_index[static_cast<std::size_t>(r)];
      if (q >= 0) a11[static_cast<std::size_t>(q) * k + p] = a;
    }
    inv[p * k + p] = 1.0;
  }
  // [A11 | I] -> [I | A11^-1], A11 indexed (row of R1, basic column).
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t p = c;
    for (std::size_t i = c + 1; i < k; ++i) {
      if (std::abs(a11[i * k + c]) > std::abs(a11[p * k + c])) p = i;
    }
    if (std::abs(a11[p * k + c]) < kSingular) return false;
    if (p != c) {
      std::swap_ranges(&a11[p * k], &a11[p * k] + k, &a11[c * k]);
      std::swap_ranges(&inv[p * k], &inv[p * k] + k, &inv[c * k]);
    }
    const double scale = 1.0 / a11[c * k + c];
    double* __restrict ac = &a11[c * k];
    double* __restrict ic = &inv[c * k];
    for (std::size_t j = 0; j < k; ++j) {
      ac[j] *= scale;
      ic[j] *= scale;
    }
    for (std::size_t i = 0; i < k; ++i) {
      if (i == c) continue;
      const double f = a11[i * k + c];
      if (f == 0.0) continue;
      subtract_scaled(&a11[i * k], f, ac, k);
      subtract_scaled(&inv[i * k], f, ic, k);
    }
  }
  // inv's row c is now row c of A11^-1 as a map from R1's rows to the basic columns: the
  // inverse row of the basic column S_c. A basic activity's row r: (a_r,S A11^-1, -e_r).
  for (std::size_t i = 0; i < m; ++i) std::fill_n(&inverse_[i * stride_], m, 0.0);
  for (std::size_t c = 0; c < k; ++c) {
    std::copy_n(&inv[c * k], k, &inverse_[static_cast<std::size_t>(structural[c]) * stride_]);
  }
  std::vector<int> column_place(static_cast<std::size_t>(n_), -1);  // basic column -> c
  for (std::size_t c = 0; c < k; ++c) {
    column_place[static_cast<std::size_t>(basic_[static_cast<std::size_t>(structural[c])])] =
        static_cast<int>(c);
  }
  for (std::size_t r = 0; r < m; ++r) {
    const int i = pos_[static_cast<std::size_t>(n_) + r];
    if (i < 0) continue;
    double* row = &inverse_[static_cast<std::size_t>(i) * stride_];
    for (const auto& [j, a] : row_entries_[r]) {
      const int c = column_place[static_cast<std::size_t>(j)];
      if (c < 0) continue;
      subtract_scaled(row, -a, &inv[static_cast<std::size_t>(c) * k], k);
    }
    row[slot_[r]] = -1.0;
  }
  compute_values();
  return true;
}

void DenseLp::compute_values() {
  const auto m = static_cast<std::size_t>(m_);
  // x_B = -B^-1 (N x_N): the rows are A x - s = 0.
  work_.assign(m, 0.0);
  for (int v = 0; v < n_ + m_; ++v) {
    const auto vu = static_cast<std::size_t>(v);
    if (pos_[vu] >= 0 || x_[vu] == 0.0) continue;
    if (v >= n_) {
      work_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(v - n_)])] -= x_[vu];
    } else {
      for (const auto& [r, a] : column_entries_[vu])
        work_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(r)])] += a * x_[vu];
    }
  }
  std::vector<double> y(m, 0.0);
  weight_.assign(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    const double* inv = &inverse_[i * stride_];
    x_[static_cast<std::size_t>(basic_[i])] = -dot(inv, work_.data(), m);
    weight_[i] = dot(inv, inv, m);
    const double cb = cost_[static_cast<std::size_t>(basic_[i])];
    if (cb != 0.0) {
      for (std::size_t c = 0; c < m; ++c) y[c] += cb * inv[c];
    }
  }
  for (int v = 0; v < n_ + m_; ++v) {
    const auto vu = static_cast<std::size_t>(v);
    d_[vu] = pos_[vu] >= 0 ? 0.0 : cost_[vu] - column_dot(v, y.data());
  }
}

// Leaving row: the largest infeasibility scaled by its steepest-edge weight (-1: none, the
// basis is primal feasible).
int DenseLp::leaving_row() const {
  int r = -1;
  double best = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(m_); ++i) {
    const auto v = static_cast<std::size_t>(basic_[i]);
    const double below = lo_[v] - x_[v];
    const double above = x_[v] - hi_[v];
    const double infeasibility = std::max(below, above);
    if (infeasibility <= kPrimalTolerance * (1.0 + std::abs(x_[v]))) continue;
    const double score = infeasibility * infeasibility / std::max(weight_[i], 1e-12);
    if (score > best) {
      best = score;
      r = static_cast<int>(i);
    }
  }
  return r;
}

// The pivot row alpha_j = (row r of B^-1) a_j of the nonbasic variables.
// By columns (a gather a nonbasic column, no scattered stores): the budget row alone
// has an entry in every edge column, and the dense rows of rho would each scatter one.
// rho first by rows (not slots): one load an entry in the columns' loop.
void DenseLp::compute_pivot_row(int r) {
  const auto m = static_cast<std::size_t>(m_);
  const double* rho = inverse_row(r);
  work_.resize(m);
  // The nonbasic variables with a nonzero alpha, in index order, are listed (nonzero_):
  // the ratio test and the reduced costs' update look at no other.
  nonzero_.clear();
  for (std::size_t c = 0; c < m; ++c) work_[c] = rho[slot_[c]];
  for (std::size_t j = 0; j < static_cast<std::size_t>(n_); ++j) {
    if (pos_[j] >= 0) {
      row_alpha_[j] = 0.0;
      continue;
    }
    double s = 0.0;
    for (const auto& [c, a] : column_entries_[j]) s += a * work_[static_cast<std::size_t>(c)];
    row_alpha_[j] = s;
    if (s != 0.0) nonzero_.push_back(static_cast<int>(j));
  }
  for (std::size_t c = 0; c < m; ++c) {
    const std::size_t v = static_cast<std::size_t>(n_) + c;
    row_alpha_[v] = -work_[c];
    if (pos_[v] < 0 && work_[c] != 0.0) nonzero_.push_back(static_cast<int>(v));
  }
}

// The ratio of nonbasic j in the ratio test (-1: none), `slack` the tolerance allowed.
double DenseLp::ratio_of(std::size_t j, double slack, bool to_lower) const {
  const double a = row_alpha_[j];
  const double s = to_lower ? -a : a;  // > 0: raising x_j moves x_leave towards its bound
  if (at_upper_[j] == 0 && s > kPivotTolerance) return (std::max(d_[j], 0.0) + slack) / s;
  if (at_upper_[j] != 0 && s < -kPivotTolerance) return (std::max(-d_[j], 0.0) + slack) / -s;
  return -1.0;
}

// Harris's two-pass ratio test: the largest step with every reduced cost within the
// tolerance, then the largest pivot among the ratios within it. The entering variable,
// kDualUnbounded, or -1 (no pivot large enough).
int DenseLp::entering_column(bool to_lower) {
  // The first pass keeps the variables with a ratio (in index order, as the second pass
  // takes the first of equal pivots): the second runs over those alone.
  double max_step = -1.0;
  candidates_.clear();
  for (const int jv : nonzero_) {
    const auto j = static_cast<std::size_t>(jv);
    if (lo_[j] == hi_[j]) continue;
    const double t = ratio_of(j, kHarrisTolerance, to_lower);
    if (t < 0.0) continue;
    candidates_.push_back(static_cast<int>(j));
    if (max_step < 0.0 || t < max_step) max_step = t;
  }
  if (max_step < 0.0) return kDualUnbounded;
  int q = -1;
  double largest = 0.0;
  for (const int jc : candidates_) {
    const auto j = static_cast<std::size_t>(jc);
    const double t = ratio_of(j, 0.0, to_lower);
    if (t < 0.0 || t > max_step) continue;
    if (std::abs(row_alpha_[j]) > largest) {
      largest = std::abs(row_alpha_[j]);
      q = static_cast<int>(j);
    }
  }
  return q;
}

// A reduced cost the Harris step left slightly on the wrong side of nonbasic j.
bool DenseLp::wrong_side(std::size_t j) const {
  if (lo_[j] == hi_[j]) return false;
  return at_upper_[j] == 0 ? d_[j] < -kDualTolerance : d_[j] > kDualTolerance;
}

// The pivot: row r leaves (to its lower bound with `to_lower`, `delta` away from it), q
// enters. `every`: check every nonbasic variable's side (a solve's first pivot and the one
// after a refactorisation, which recomputes all reduced costs).
void DenseLp::pivot_on(int r, int q, double pivot, double delta, bool to_lower, bool every) {
  const auto m = static_cast<std::size_t>(m_);
  const int leave = basic_[static_cast<std::size_t>(r)];
  const auto lu = static_cast<std::size_t>(leave);
  const auto qu = static_cast<std::size_t>(q);
  const double theta_d = d_[qu] / row_alpha_[qu];
  const double theta_p = delta / pivot;
  for (std::size_t i = 0; i < m; ++i) {
    x_[static_cast<std::size_t>(basic_[i])] -= theta_p * column_alpha_[i];
  }
  x_[qu] += theta_p;
  x_[lu] = to_lower ? lo_[lu] : hi_[lu];
  // The reduced costs, and in the same pass the ones the Harris step left slightly on the
  // wrong side (moved after the inverse's update, below). Only the reduced costs with a
  // nonzero alpha change; after the first check the others are on their side still (the
  // wrong ones are moved below).
  wrong_.clear();
  if (every) {
    for (std::size_t j = 0; j < static_cast<std::size_t>(n_ + m_); ++j) {
      if (pos_[j] >= 0 || j == qu) continue;
      if (row_alpha_[j] != 0.0) d_[j] -= theta_d * row_alpha_[j];
      if (wrong_side(j)) wrong_.push_back(static_cast<int>(j));
    }
  } else {
    for (const int jv : nonzero_) {
      const auto j = static_cast<std::size_t>(jv);
      if (j == qu) continue;
      d_[j] -= theta_d * row_alpha_[j];
      if (wrong_side(j)) wrong_.push_back(static_cast<int>(j));
    }
  }
  d_[qu] = 0.0;
  d_[lu] = -theta_d;
  pos_[qu] = r;
  pos_[lu] = -1;
  at_upper_[lu] = to_lower ? 0 : 1;
  basic_[static_cast<std::size_t>(r)] = q;
  if (wrong_side(lu)) {
    wrong_.insert(std::lower_bound(wrong_.begin(), wrong_.end(), leave), leave);
  }
  // B^-1 after the pivot, and the steepest-edge weights from its rows. Column c of B^-1
  // is -e_i while row c's activity is basic at position i: row r is 0 in all those
  // columns but a leaving activity's own, so the update runs over the active slots (rows
  // with a nonbasic activity), the leaving activity's row joining them first, and an
  // entering activity's row leaving them after (its column is then exactly -e_r).
  if (leave >= n_) make_active(leave - n_);
  const auto active = static_cast<std::size_t>(active_);
  double* pr = inverse_row(r);
  const double inv_pivot = 1.0 / pivot;
  for (std::size_t c = 0; c < active; ++c) pr[c] *= inv_pivot;
  weight_[static_cast<std::size_t>(r)] = dot(pr, pr, active);
  for (std::size_t i = 0; i < m; ++i) {
    const double f = column_alpha_[i];
    if (i == static_cast<std::size_t>(r) || f == 0.0) continue;
    // Another basic activity's row also has its -1 outside the active slots.
    weight_[i] =
        subtract_scaled(&inverse_[i * stride_], f, pr, active) + (basic_[i] >= n_ ? 1.0 : 0.0);
  }
  if (q >= n_) make_inactive(q - n_);
  // Reduced costs the Harris step left slightly on the wrong side: a boxed variable
  // moves to its other bound, any other is taken as zero.
  for (const int jw : wrong_) {
    const auto j = static_cast<std::size_t>(jw);
    const double other = at_upper_[j] == 0 ? hi_[j] : lo_[j];
    if (std::isfinite(other)) {
      at_upper_[j] = at_upper_[j] == 0 ? 1 : 0;
      move_nonbasic(static_cast<int>(j), other);
    } else {
      d_[j] = 0.0;
    }
  }
}

DenseLp::Status DenseLp::solve(std::int64_t max_iterations) {
  apply_pending();
  row_alpha_.resize(static_cast<std::size_t>(n_ + m_));
  column_alpha_.resize(static_cast<std::size_t>(m_));
  const int refactor_every = std::max(kMinRefactor, 4 * m_);
  bool fresh = false;  // refactored since the last pivot
  for (std::int64_t it = 0;; ++it) {
    if (it >= max_iterations) return Status::Failed;
    if (since_refactor_ >= refactor_every) {
      if (!refactor()) return Status::Failed;
      fresh = true;
    }
    const int r = leaving_row();
    if (r < 0) return Status::Optimal;
    const auto lu = static_cast<std::size_t>(basic_[static_cast<std::size_t>(r)]);
    const bool to_lower = x_[lu] < lo_[lu];
    const double delta = to_lower ? x_[lu] - lo_[lu] : x_[lu] - hi_[lu];
    compute_pivot_row(r);
    const int q = entering_column(to_lower);
    if (q == kDualUnbounded) {
      // Dual unbounded: the LP is infeasible, unless the updates drifted.
      if (fresh) return Status::Infeasible;
      if (!refactor()) return Status::Failed;
      fresh = true;
      continue;
    }
    if (q < 0) return Status::Failed;
    ftran(q, column_alpha_.data());
    const double pivot = column_alpha_[static_cast<std::size_t>(r)];
    if (std::abs(pivot - row_alpha_[static_cast<std::size_t>(q)]) >
            kConsistency * (1.0 + std::abs(pivot)) ||
        std::abs(pivot) < kPivotTolerance) {
      if (fresh) return Status::Failed;
      if (!refactor()) return Status::Failed;
      fresh = true;
      continue;
    }
    pivot_on(r, q, pivot, delta, to_lower, it == 0 || fresh);
    ++iterations_;
    ++since_refactor_;
    fresh = false;
  }
}

double DenseLp::objective() const {
  double s = 0.0;
  for (std::size_t j = 0; j < static_cast<std::size_t>(n_); ++j) s += cost_[j] * x_[j];
  return s;
}

}  // namespace auvplan::exact
