#pragma once
// Route metrics of Table II, computed from the Mission's matrices.

#include "auvplan/eval/cost.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

struct RouteMetrics {
  double travel_time = 0.0;   ///< T_route, eq. 3 (legs + waypoint task times), seconds
  double distance = 0.0;      ///< sum of d_ij over the legs
  double weight = 0.0;        ///< W_R, eq. 5 (plus node profits)
  int tasks = 0;              ///< tasks done (edge tasks + waypoint tasks)
  double priority_sum = 0.0;  ///< sum of rho over tasks done
  double risk_sum = 0.0;      ///< sum of xi over tasks done
  double violation = 0.0;     ///< eq. 13
  double cost = 0.0;          ///< eq. 10
  bool feasible = false;      ///< passes every criterion of Fig. 4 (see validate())
};

/// Evaluates any route, feasible or not. Legs without an edge count +infinity time.
/// `feasible` is the full validator's verdict.
RouteMetrics evaluate(const Mission& mission, const Route& route, const CostParams& params = {});

}  // namespace auvplan
