#pragma once
// The mutable route of the local search: nodes and leg modes in flat arrays with prefix
// sums of the leg times in both directions, so that every move's change in time and
// weight is computed from the few legs it touches (moves.hpp) in O(1). Applying a move
// rebuilds the prefix sums in O(route length); moves are evaluated far more often than
// applied.

#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/model/route.hpp"
#include "planners/search/leg_table.hpp"

namespace auvplan::search {

class SearchRoute {
 public:
  SearchRoute() = default;
  /// `nodes` runs start..destination (a closed tour repeats the start at the end);
  /// `modes` has one entry per leg, or is empty (every leg in its default mode).
  void assign(const LegTable& table, std::span<const NodeIndex> nodes,
              std::span<const std::uint8_t> modes);

  /// Number of legs (positions 0..legs() hold nodes).
  int legs() const noexcept { return m_; }
  NodeIndex node(int p) const noexcept { return nodes_[static_cast<std::size_t>(p)]; }
  std::uint8_t mode(int p) const noexcept { return modes_[static_cast<std::size_t>(p)]; }
  double leg_time(int p) const noexcept { return leg_time_[static_cast<std::size_t>(p)]; }
  double leg_weight(int p) const noexcept { return leg_weight_[static_cast<std::size_t>(p)]; }
  /// Time of legs p..q-1 as travelled.
  double forward_time(int p, int q) const noexcept {
    return fwd_[static_cast<std::size_t>(q)] - fwd_[static_cast<std::size_t>(p)];
  }
  /// Time of legs p..q-1 travelled backwards in their modes; +infinity when one of them
  /// cannot be travelled backwards (directed times).
  double reverse_time(int p, int q) const noexcept {
    const auto a = static_cast<std::size_t>(p);
    const auto b = static_cast<std::size_t>(q);
    return bad_[b] != bad_[a] ? kInfinity : rev_[b] - rev_[a];
  }
  /// Position of a visited node (a closed tour's start: 0), -1 when not visited.
  int position(NodeIndex v) const noexcept { return pos_[static_cast<std::size_t>(v)]; }
  bool visited(NodeIndex v) const noexcept { return position(v) >= 0; }
  /// Total time: legs as travelled plus the waypoint task times.
  double time() const noexcept { return time_; }
  double weight() const noexcept { return weight_; }
  const std::vector<NodeIndex>& nodes() const noexcept { return nodes_; }
  const std::vector<std::uint8_t>& modes() const noexcept { return modes_; }

  /// Inserts k between positions p and p+1; the new legs get modes m1 (p->k), m2 (k->p+1).
  void insert(int p, NodeIndex k, std::uint8_t m1, std::uint8_t m2);
  /// Removes the node at position p; the new leg p-1 -> p+1 gets `mode`.
  void remove(int p, std::uint8_t mode);
  /// 2-opt: reverses positions i+1..j; new legs i -> j (m1) and i+1 -> j+1 (m2).
  void reverse(int i, int j, std::uint8_t m1, std::uint8_t m2);
  /// Or-opt: moves positions i..e between p and p+1 (p < i-1 or p > e), reversed or not.
  /// modes: the closing leg i-1 -> e+1, then the legs into and out of the segment.
  void move_segment(int i, int e, int p, bool reversed, const std::uint8_t modes[3]);
  /// Double bridge: A B C D -> A C B D for cut positions 0 < p1 < p2 < p3 < legs().
  void double_bridge(int p1, int p2, int p3);
  void set_mode(int p, std::uint8_t mode);
  /// Replaces the `len` nodes at positions p..p+len-1 by `ks` (len 0: inserts them between
  /// p-1 and p); `modes` holds the ks.size() + 1 new legs' modes, first to last.
  void replace_run(int p, int len, std::span<const NodeIndex> ks, const std::uint8_t* modes);
  /// Exchanges the waypoints at positions p < q; modes: the new legs in swap_delta's order.
  void swap(int p, int q, const std::uint8_t* modes);

  Route to_route() const;

 private:
  void recompute();

  const LegTable* table_ = nullptr;
  int m_ = 0;
  std::vector<NodeIndex> nodes_;
  std::vector<std::uint8_t> modes_;
  std::vector<double> leg_time_;
  std::vector<double> leg_weight_;
  std::vector<double> fwd_;
  std::vector<double> rev_;
  std::vector<std::int32_t> bad_;
  std::vector<std::int32_t> pos_;
  std::vector<NodeIndex> scratch_nodes_;
  std::vector<std::uint8_t> scratch_modes_;
  double time_ = 0.0;
  double weight_ = 0.0;
};

}  // namespace auvplan::search
