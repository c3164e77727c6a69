#pragma once
// Separation of the exact planner's lazy constraints: logical cuts (an edge implies its
// nodes), edge-once cuts (directed model), task-implies-travel cuts, and generalized
// subtour elimination constraints (GSECs), by connected components first and then by
// minimum s-k cuts (max-flow) on the support graph of the LP solution, then 2-matching
// (blossom) inequalities found by the odd-component heuristic (blossoms.cpp).

#include <cstdint>
#include <vector>

#include "max_flow.hpp"
#include "op_model.hpp"

namespace auvplan::exact {

inline constexpr double kViolation = 1e-6;  ///< a cut must be violated by more than this
inline constexpr double kSupport = 1e-9;    ///< edges below this value are not in the support graph

struct SeparationStats {
  std::int64_t rounds = 0;
  std::int64_t logical = 0;
  std::int64_t component = 0;
  std::int64_t mincut = 0;
  std::int64_t blossom = 0;
  std::int64_t blossom_exact = 0;  ///< of the blossoms, found by the Gomory-Hu search
};

class Separator {
 public:
  explicit Separator(const OpModel& model);

  /// Appends cuts violated by `x` (more than the tolerance) to `out`; returns how many.
  /// Finds a violated cut whenever an integral x is not a route.
  int separate(const double* x, std::vector<SparseRow>& out);

  /// Columns fixed to zero for the whole search (1 = fixed; empty = none): they are left
  /// out of every cut separated from now on.
  void set_fixed(std::vector<std::uint8_t> fixed);
  /// Removes the fixed columns from a row (they are zero in every route still searched).
  void strip_fixed(SparseRow& row) const;

  /// While on, every GSEC and blossom row gets a tag (SparseRow::tag) that lets reform()
  /// write it again later, in its sparsest form on the columns not fixed by then.
  void set_recording(bool on) noexcept { recording_ = on; }
  /// Rewrites a tagged row in its sparsest form on the columns not fixed (then strips the
  /// fixed columns); an untagged row is only stripped.
  void reform(SparseRow& row);
  /// The coefficient of model column `column` in the row written with tag `tag`, in the form
  /// it was written in (also for a column it was stripped of): what the column brings to
  /// that row when it joins the LP. 0 for an untagged row (tag < 0): those rows hold only
  /// the columns of one edge and its waypoints.
  double coefficient(int tag, int column) const;
  /// Adds `dual` times coefficient(tag, c) to into[c] for every travel column c.
  void add_dual(int tag, double dual, std::vector<double>& into) const;

  const SeparationStats& stats() const noexcept { return stats_; }
  /// Whether blossom inequalities are separated (on by default).
  void set_blossoms(bool on) noexcept { blossoms_ = on; }
  /// Whether the exact (Gomory-Hu, Letchford-Reinelt-Theis) blossom search runs when the
  /// heuristic finds nothing (off by default; needs blossoms on).
  void set_exact_blossoms(bool on) noexcept { exact_blossoms_ = on; }
  /// From the call after `rounds` more calls on (-1: never, the default), blossoms are also
  /// separated in a call that finds violated GSECs, not only in one that finds none.
  void set_blossoms_with_gsecs_after(std::int64_t rounds) noexcept {
    combine_from_ = rounds < 0 ? -1 : stats_.rounds + rounds;
  }

 private:
  int separate_all(const double* x, std::vector<SparseRow>& out);
  // The stages of separate_all: the logical cuts (and the support), the GSECs of the
  // support's components away from the start, and the exact GSECs by min cuts. Each
  // returns the cuts it added.
  int separate_logical(std::vector<SparseRow>& out);
  int separate_components(std::vector<SparseRow>& out);
  int separate_gsecs_exact(std::vector<SparseRow>& out);
  void add_gsec(const std::vector<std::uint8_t>& in_s, NodeIndex k, std::vector<SparseRow>& out);
  // The GSEC of `side` (1 = S with k, 2 = the start's side, 0 = neither) in its sparsest form.
  // Returns the form written (see coefficient()).
  int write_gsec(const std::vector<std::uint8_t>& side, NodeIndex k,
                 std::vector<SparseRow>& out) const;
  bool live(int c) const;  // a column not fixed
  // Fast 2-matching (blossom) inequalities: handles from the fractional support.
  int separate_blossoms(std::vector<SparseRow>& out);
  // Exact blossom separation: the cuts of a Gomory-Hu tree under min(x_e, 1 - x_e).
  int separate_blossoms_exact(std::vector<SparseRow>& out);
  // Emits the blossom on handle in_h (per node) with teeth (pair indices) in its sparsest form.
  void add_blossom(const std::vector<std::uint8_t>& in_h, const std::vector<int>& teeth,
                   std::vector<SparseRow>& out);
  double travel_value(const Pair& p) const;
  int find(int i);

  const OpModel& model_;
  const double* x_ = nullptr;
  std::vector<double> y_;
  std::vector<int> parent_;
  SeparationStats stats_;
  bool blossoms_ = true;
  bool exact_blossoms_ = false;
  std::int64_t combine_from_ = -1;  // stats_.rounds from which blossoms join GSEC rounds
  std::vector<std::uint8_t> fixed_;
  std::vector<int> live_pairs_;  // pairs with a travel column not fixed (all when none is)
  std::vector<int> support_;     // pairs with a travel value above 0 in this call's x

  MaxFlow flow_;  ///< the support graph of the GSEC min-cut search
  std::vector<std::uint8_t> side_;
  std::vector<std::uint8_t> tooth_;
  struct Record {
    bool blossom = false;
    std::vector<std::uint8_t> set;  // blossom: the handle; GSEC: the sides
    std::vector<int> teeth;         // blossom: pair indices
    NodeIndex k = -1;               // GSEC: its node
    int form = 0;                   // the form written (write_gsec's, add_blossom's)
  };
  // The coefficient of a travel column of pair `pi` in the recorded row.
  double pair_coefficient(const Record& rec, std::size_t pi) const;
  bool recording_ = false;
  std::vector<Record> records_;
};

}  // namespace auvplan::exact
