#pragma once
// A bounded dual simplex for the small LPs of the own branch-and-cut tree: min c x subject
// to lo_r <= a_r x <= hi_r and l <= x <= u, with the basis inverse held as an explicit dense
// matrix. A node of the tree changes a few column bounds or appends a few cut rows, and the
// dual simplex goes on from the basis it holds: no start-up, no factorization to rebuild.
// On a G1 union's LP (about 90 rows, 170 columns) a re-solve after a bound change takes
// about 60-80 us against CLP's 250-300 us (CLP's fixed cost a solve is ~100 us, and
// ~20 us an iteration at this size). A row whose activity is basic (a slack cut) costs the
// inverse's updates nothing: its column is a unit vector, kept out of the updated block, and
// refactoring inverts only the block of the basic columns and the tight rows. Not a
// general LP solver: when a basis goes singular or
// a solve runs out of iterations it says so (Status::Failed) and the caller falls back to
// CLP; docs/planner-exact.md.

#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "op_model.hpp"

namespace auvplan::exact {

// Leaves new elements of a vector uninitialised: the inverse's block is written before it is
// read, and zeroing a fresh block touches every page of it, ~9 us a 4 KiB page fault on the
// development VM (a G2 root loop's inverse growing to 532 x 532: 5.6 ms).
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

class DenseLp {
 public:
  enum class Status { Optimal, Infeasible, Failed };
  /// Where a variable (column or row activity) is in the basis.
  enum class Place : std::uint8_t { Basic, AtLower, AtUpper };

  /// The LP with `cost.size()` structural variables and no rows; `cost` is minimised. Every
  /// column needs a finite bound on each side (the branch-and-cut's are 0/1: a start at the
  /// bound its cost asks for is then dual feasible); InternalError otherwise.
  DenseLp(std::vector<double> cost, std::vector<double> lower, std::vector<double> upper);

  /// Appends rows; each row's activity becomes basic (the basis stays dual feasible).
  void add_rows(const std::vector<SparseRow>& rows);
  /// A column to append: its cost, finite bounds and (row, value) entries.
  struct NewColumn {
    double cost = 0.0;
    double lower = 0.0;
    double upper = 1.0;
    std::vector<std::pair<int, double>> entries;
  };
  /// Appends nonbasic columns, each at the bound its reduced cost at the current duals asks
  /// for (the basis stays dual feasible; a column that improves the LP makes it primal
  /// infeasible, for the next solve()). Its index follows the columns so far.
  void add_columns(const std::vector<NewColumn>& columns);
  /// Removes rows whose activities are basic (the basis of the rest stays optimal). False,
  /// and nothing removed, when one of them is nonbasic. `rows` sorted ascending.
  bool delete_rows(const std::vector<int>& rows);
  /// Sets a basis (a place for every column, then every row) and refactors; false when it
  /// is not one (wrong count of basic variables, or singular).
  bool set_basis(const std::vector<Place>& columns, const std::vector<Place>& rows);
  void set_column_bounds(int column, double lower, double upper);

  /// Dual simplex from the current basis; at most `max_iterations` pivots.
  Status solve(std::int64_t max_iterations);

  int rows() const noexcept { return m_; }
  int columns() const noexcept { return n_; }
  double objective() const;
  /// Column values (size columns()).
  const double* solution() const noexcept { return x_.data(); }
  /// Reduced costs of the columns (min form: >= 0 at lower, <= 0 at upper).
  const double* reduced_costs() const noexcept { return d_.data(); }
  double row_activity(int row) const { return x_[static_cast<std::size_t>(n_ + row)]; }
  /// The row's dual value as CLP's getRowPrice() gives it: reduced cost = cost - a_j . duals.
  double row_dual(int row) const { return d_[static_cast<std::size_t>(n_ + row)]; }
  bool row_basic(int row) const { return pos_[static_cast<std::size_t>(n_ + row)] >= 0; }
  /// Where variable v is (v < columns(): a column; columns() + r: row r's activity).
  Place place(int v) const {
    const auto u = static_cast<std::size_t>(v);
    return pos_[u] >= 0 ? Place::Basic : (at_upper_[u] != 0 ? Place::AtUpper : Place::AtLower);
  }
  double column_lower(int column) const { return lo_[static_cast<std::size_t>(column)]; }
  double column_upper(int column) const { return hi_[static_cast<std::size_t>(column)]; }
  std::int64_t iterations() const noexcept { return iterations_; }

 private:
  // The steps of solve(): one dual simplex pivot.
  static constexpr int kDualUnbounded = -2;
  int leaving_row() const;
  void compute_pivot_row(int r);
  double ratio_of(std::size_t j, double slack, bool to_lower) const;
  int entering_column(bool to_lower);
  bool wrong_side(std::size_t j) const;
  void pivot_on(int r, int q, double pivot, double delta, bool to_lower, bool every);
  bool refactor();
  void compute_values();
  double column_dot(int j, const double* v) const;
  void ftran(int j, double* out) const;          // out = B^-1 a_j
  void move_nonbasic(int j, double to);          // x_j := to, x_B updated
  void apply_pending();                          // x_B after set_column_bounds' moves
  void defer_move(std::size_t j, double delta);  // column j moved by delta: into pending_
  static void check_bounds(std::size_t column, double lower, double upper);  // finite, ordered
  void swap_slots(int a, int b);  // two columns of the inverse trade places
  void make_active(int row);      // row's slot into the active ones
  void make_inactive(int row);    // and out
  double* inverse_row(int i) { return &inverse_[static_cast<std::size_t>(i) * stride_]; }
  const double* inverse_row(int i) const {
    return &inverse_[static_cast<std::size_t>(i) * stride_];
  }

  int n_ = 0;  // structural columns; variable n_ + r is row r's activity
  int m_ = 0;
  // Rows, sparse, and the same entries by column.
  std::vector<std::vector<std::pair<int, double>>> row_entries_;
  std::vector<std::vector<std::pair<int, double>>> column_entries_;
  std::vector<double> cost_;  // every variable (rows: 0)
  std::vector<double> lo_, hi_;
  std::vector<double> x_, d_;
  std::vector<int> basic_;  // row position -> variable
  std::vector<int> pos_;    // variable -> row position, -1 when nonbasic
  std::vector<std::uint8_t> at_upper_;
  // m_ x m_, row-major with `stride_`: row i for the basic variable at position i, column
  // slot_[r] for row r. The slots [0, active_) hold the rows whose activity is nonbasic;
  // a row whose activity is basic at position i has the column -e_i.
  std::vector<double, UninitialisedAllocator<double>> inverse_;
  std::vector<int> slot_;      // row -> its column of the inverse
  std::vector<int> slot_row_;  // column of the inverse -> row
  int active_ = 0;
  std::vector<double> weight_;  // dual steepest-edge weights: |row i of B^-1|^2
  std::size_t stride_ = 0;
  std::int64_t iterations_ = 0;
  int since_refactor_ = 0;
  std::vector<double> pending_;  // sum of a_j x (change of x_j) not yet in x_B
  bool has_pending_ = false;
  // Scratch.
  std::vector<double> row_alpha_, column_alpha_, work_;
  std::vector<double> a11_, a11_inverse_;  // refactor(): the block and its inverse
  std::vector<int> candidates_;            // the ratio test's eligible variables
  std::vector<int> wrong_;                 // reduced costs on the wrong side after a pivot
  std::vector<int> nonzero_;  // nonbasic variables with a nonzero alpha in the pivot row
  mutable std::vector<std::pair<int, double>> ftran_entries_;  // ftran's column by slot
};

}  // namespace auvplan::exact
