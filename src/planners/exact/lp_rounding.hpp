#pragma once
// Rounding of an LP solution into a route, the primal heuristic of both branch-and-cut
// trees (CBC's and the own one).

#include <cstdint>
#include <vector>

#include "auvplan/model/quickest_times.hpp"
#include "auvplan/model/route.hpp"
#include "op_model.hpp"

namespace auvplan::exact {

class LpRounding {
 public:
  /// Rounds on the model's edges, or on those with a flag in `usable` (one an edge of the
  /// mission; empty: all): a branch-and-cut's core, where a route through any other edge
  /// weighs no more than the incumbent. The quickest ways to the destination that close
  /// each walk are then the core's too.
  LpRounding(const OpModel& om, std::vector<std::uint8_t> usable);

  /// Walks from the start along the largest travel values while the destination stays
  /// reachable in time, closes the route by a quickest way, then inserts nodes greedily
  /// with scores biased by their y values. `x` is over the model's columns. Empty when the
  /// walk cannot be closed.
  Route round(const double* x);

 private:
  double time_to_destination(NodeIndex v) const;
  NodeIndex toward_destination(NodeIndex v) const;

  const OpModel* om_;
  std::vector<std::uint8_t> usable_;
  QuickestTimes quickest_;  // over usable_ (unused when it is empty)
  std::vector<std::uint8_t> visited_;
  std::vector<double> bias_;
};

}  // namespace auvplan::exact
