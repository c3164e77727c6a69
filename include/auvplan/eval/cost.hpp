#pragma once
// The paper's cost function (eq. 10-14) and its coefficients.

namespace auvplan {

/// Coefficients of eq. 10-14. Defaults and the normalisation are documented in
/// docs/model.md: Cost_Route is divided by T_available so that both terms of eq. 10 are
/// dimensionless and comparable across missions.
struct CostParams {
  double phi1 = 0.5;                 ///< weight of Cost_Task in eq. 10
  double phi2 = 0.5;                 ///< weight of Cost_Route in eq. 10
  double eta = 1.0;                  ///< risk coefficient in eq. 14
  double beta = 1.0;                 ///< priority coefficient in eq. 14
  double gamma = 100.0;              ///< violation impact in eq. 11
  bool normalise_route_cost = true;  ///< divide eq. 11 by T_available
};

/// eq. 13: max(1 - T_available / T_travel, 0).
double violation(double travel_time, double time_available) noexcept;

/// eq. 14: eta * sum(xi) / (beta * sum(rho)); a route with no priority collected costs
/// 1e6 (it does nothing useful; the paper leaves 0/0 undefined).
double task_cost(double risk_sum, double priority_sum, const CostParams& p) noexcept;

/// eq. 11/12: |T_route - T_available| * (1 + gamma * Viol), optionally / T_available.
double route_cost(double travel_time, double time_available, const CostParams& p) noexcept;

/// eq. 10.
double total_cost(double risk_sum, double priority_sum, double travel_time, double time_available,
                  const CostParams& p) noexcept;

}  // namespace auvplan
