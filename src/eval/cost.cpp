#include "auvplan/eval/cost.hpp"

#include <algorithm>
#include <cmath>

namespace auvplan {

double violation(double travel_time, double time_available) noexcept {
  if (!(travel_time > 0.0)) return 0.0;
  return std::max(1.0 - time_available / travel_time, 0.0);
}

double task_cost(double risk_sum, double priority_sum, const CostParams& p) noexcept {
  if (!(priority_sum > 0.0) || p.beta == 0.0) return 1e6;
  return (p.eta * risk_sum) / (p.beta * priority_sum);
}

double route_cost(double travel_time, double time_available, const CostParams& p) noexcept {
  double c = std::abs(travel_time - time_available) *
             (1.0 + p.gamma * violation(travel_time, time_available));
  if (p.normalise_route_cost) c /= time_available;
  return c;
}

double total_cost(double risk_sum, double priority_sum, double travel_time, double time_available,
                  const CostParams& p) noexcept {
  return p.phi1 * task_cost(risk_sum, priority_sum, p) +
         p.phi2 * route_cost(travel_time, time_available, p);
}

}  // namespace auvplan
