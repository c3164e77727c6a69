#pragma once
// Rounding of an LP solution into a route, the primal heuristic of both branch-and-cut
// trees (CBC's and the lean one).

#include <cstdint>
#include <vector>

#include "auvplan/model/route.hpp"
#include "op_model.hpp"

namespace auvplan::exact {

class LpRounding {
 public:
  /// Walks from the start along the largest travel values while the destination stays
  /// reachable in time, closes the route by a shortest way, then inserts nodes greedily
  /// with scores biased by their y values. `x` is over the model's columns. Empty when the
  /// walk cannot be closed.
  Route round(const OpModel& om, const double* x);

 private:
  std::vector<std::uint8_t> visited_;
  std::vector<double> bias_;
};

}  // namespace auvplan::exact
