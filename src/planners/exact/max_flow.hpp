#pragma once
// An undirected max-flow (Dinic, iterative augmenting paths) for the exact planner's
// separation: min s-k cuts of the LP support (GSECs) and the Gomory-Hu tree of the exact
// blossom search. Nodes 0..n-1; each edge is one arc pair (k, k ^ 1).

#include <vector>

namespace auvplan::exact {

class MaxFlow {
 public:
  /// Removes every edge; the graph gets n nodes.
  void reset(int n);
  /// An undirected edge a - b of capacity c (both directions).
  void add_edge(int a, int b, double c);
  /// Max-flow from src to sink, stopped once it reaches `limit`; afterwards source_side(i)
  /// says whether i is reachable from src in the final residual graph.
  double run(int src, int sink, double limit);
  bool source_side(int i) const { return level_[static_cast<std::size_t>(i)] >= 0; }

 private:
  bool bfs(int src, int sink, bool to_sink);
  double augment(int src, int sink);

  std::vector<int> first_, head_, next_, level_, iter_, queue_, path_;
  std::vector<double> cap_, res_;
};

}  // namespace auvplan::exact
