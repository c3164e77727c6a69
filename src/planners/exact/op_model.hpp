#pragma once
// The integer program of the exact planner, independent of the LP solver: columns (node,
// travel and task-done variables), the structural rows, and the translation between a
// route and a 0/1 vector. See docs/planner-exact.md for the formulation.

#include <cstdint>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan::exact {

/// A sparse linear row lo <= sum val[k] * x[idx[k]] <= hi.
struct SparseRow {
  std::vector<int> idx;
  std::vector<double> val;
  double lo = 0.0;
  double hi = 0.0;
  int tag = -1;  ///< the separator's record of the cut (Separator::reform), -1 if none
};

enum class ColumnKind : std::uint8_t { Node, Travel, Task };

struct Column {
  ColumnKind kind = ColumnKind::Node;
  NodeIndex tail = 0;   ///< node (Node), tail of the arc / lower endpoint (Travel, Task)
  NodeIndex head = 0;   ///< head of the arc / upper endpoint (Travel, Task)
  int pair = -1;        ///< index into OpModel::pairs (Travel, Task)
  double time = 0.0;    ///< coefficient in the time budget row
  double weight = 0.0;  ///< objective coefficient (maximised)
  double lb = 0.0;
  double ub = 1.0;
};

/// One usable undirected edge {a, b} and its columns.
struct Pair {
  NodeIndex a = 0;
  NodeIndex b = 0;
  EdgeIndex edge = kNoEdge;
  int travel[2] = {-1, -1};  ///< undirected: travel[0]; directed: a->b, b->a (-1 if unusable)
  int task = -1;             ///< task-done column (allow_transit), -1 if none
};

class OpModel {
 public:
  /// Builds the model on the edges that pass the reachability test (an edge i-j stays only
  /// when some start -> i -> j -> destination walk fits the time available).
  explicit OpModel(const Mission& mission);

  const Mission& mission() const noexcept { return *mission_; }
  bool directed() const noexcept { return directed_; }
  bool closed() const noexcept { return closed_; }
  NodeIndex start() const noexcept { return start_; }
  NodeIndex destination() const noexcept { return dest_; }
  std::size_t nodes() const noexcept { return node_col_.size(); }
  /// Column of y_i, or -1 when node i can never be on a feasible route.
  int node_col(NodeIndex i) const noexcept { return node_col_[static_cast<std::size_t>(i)]; }
  const std::vector<Column>& columns() const noexcept { return cols_; }
  const std::vector<Pair>& pairs() const noexcept { return pairs_; }
  const std::vector<SparseRow>& rows() const noexcept { return rows_; }
  /// Proven by the shortest-path test: no route fits the time available.
  bool trivially_infeasible() const noexcept { return infeasible_; }
  /// The shortest (in time) start -> destination route, empty for closed tours or when
  /// infeasible: a feasible route of last resort.
  const Route& shortest_route() const noexcept { return shortest_; }

  /// Objective value (weight) of a column vector.
  double weight_of(const double* x) const;
  /// The route encoded by an integral vector; empty when x is not one simple path/tour
  /// covering every node with y_i = 1.
  Route extract_route(const double* x) const;
  /// The 0/1 vector of a route; empty when the route uses something the model lacks.
  std::vector<double> encode(const Route& route) const;

  /// Pairs incident to node i.
  const std::vector<int>& pairs_at(NodeIndex i) const noexcept {
    return pairs_at_[static_cast<std::size_t>(i)];
  }
  /// Shortest time from i to the destination (node times after i), +infinity if none.
  double time_to_destination(NodeIndex i) const noexcept {
    return back_[static_cast<std::size_t>(i)];
  }
  /// The next node on a shortest way from i to the destination, -1 at the destination.
  NodeIndex toward_destination(NodeIndex i) const noexcept {
    return toward_dest_[static_cast<std::size_t>(i)];
  }

  /// Travel columns of the pair joining i and j; -1 if none.
  int pair_of(NodeIndex i, NodeIndex j) const;

 private:
  const Mission* mission_;
  bool directed_ = false;
  bool closed_ = false;
  bool infeasible_ = false;
  NodeIndex start_ = 0;
  NodeIndex dest_ = 0;
  std::vector<int> node_col_;
  std::vector<Column> cols_;
  std::vector<Pair> pairs_;
  std::vector<SparseRow> rows_;
  std::vector<std::vector<int>> pairs_at_;  ///< pairs incident to each node
  Route shortest_;
  std::vector<double> back_;
  std::vector<NodeIndex> toward_dest_;
};

}  // namespace auvplan::exact
