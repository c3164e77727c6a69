#pragma once
// The halves of an exchange: a "spend" move that gains weight and costs time (an insertion,
// a path insertion, a leg's task done) and a "free" move that saves time (a removal, a run
// removal, a leg's task given up). Ratio insertion's last scan records the spend moves of
// the route it leaves, so that the exchange that follows need not scan again.

#include <cstdint>
#include <vector>

#include "planners/search/leg_table.hpp"

namespace auvplan::search {

struct ExchangeOp {
  enum Kind : std::uint8_t { Insert, InsertPath, Remove, RemoveRun, Toggle } kind;
  int p;        ///< leg (Insert, Toggle) or first position (Remove, RemoveRun)
  NodeIndex k;  ///< inserted node (Insert; InsertPath: the first)
  double dt;
  double dw;
  std::uint8_t modes[4];
  NodeIndex k2 = -1;  ///< InsertPath: the second inserted node
  NodeIndex k3 = -1;  ///< InsertPath: the third (-1: a path of two)
};

struct ExchangeOps {
  std::vector<ExchangeOp> spend;
  std::vector<ExchangeOp> free;
  /// spend holds the current route's best insertions and SearchState::free its unvisited,
  /// non-tabu waypoints (set by ratio insertion's recording scan).
  bool spend_ready = false;
};

}  // namespace auvplan::search
