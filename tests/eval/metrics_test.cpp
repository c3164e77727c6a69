// Table II metrics of a route (eq. 3, 5, 10-14) on hand-computed missions.

#include "auvplan/eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "auvplan/eval/validator.hpp"
#include "eval/test_missions.hpp"

namespace auvplan {
namespace {

using testing::grid_spec;
using testing::ids;

constexpr double kDiag = 141.42135623730951;  // sqrt(100^2 + 100^2)

TEST(Metrics, RouteTimeWeightAndCostOnTheGrid) {
  const Mission m(grid_spec());
  const RouteMetrics r = evaluate(m, ids(m, {"s", "a", "b", "d"}));
  // eq. 3: (100 + 10) + 100 + (100 + 5) = 315 s
  EXPECT_DOUBLE_EQ(r.travel_time, 315.0);
  EXPECT_DOUBLE_EQ(r.distance, 300.0);
  // eq. 5: 4/2 + 1/4 = 2.25
  EXPECT_DOUBLE_EQ(r.weight, 2.25);
  EXPECT_EQ(r.tasks, 2);
  EXPECT_DOUBLE_EQ(r.priority_sum, 5.0);
  EXPECT_DOUBLE_EQ(r.risk_sum, 6.0);
  EXPECT_DOUBLE_EQ(r.violation, 0.0);
  // eq. 10: 0.5 * (6 / 5) + 0.5 * |315 - 1000| / 1000 = 0.6 + 0.3425 = 0.9425
  EXPECT_NEAR(r.cost, 0.9425, 1e-12);
  EXPECT_TRUE(r.feasible);
}

TEST(Metrics, LongerRouteCollectsMore) {
  const Mission m(grid_spec());
  const RouteMetrics r = evaluate(m, ids(m, {"s", "a", "c", "b", "d"}));
  // 110 + 100 + 141.42 + 105 = 456.42 s; weight 2 + 3 + 0.25 = 5.25 over 3 tasks
  EXPECT_NEAR(r.travel_time, 315.0 + kDiag, 1e-9);
  EXPECT_NEAR(r.distance, 300.0 + kDiag, 1e-9);
  EXPECT_DOUBLE_EQ(r.weight, 5.25);
  EXPECT_EQ(r.tasks, 3);
  // sum xi = 2 + 1 + 4 = 7, sum rho = 4 + 3 + 1 = 8
  const double expected = 0.5 * 7.0 / 8.0 + 0.5 * (1000.0 - 315.0 - kDiag) / 1000.0;
  EXPECT_NEAR(r.cost, expected, 1e-12);
}

TEST(Metrics, LateRouteHasViolationAndPenalisedCost) {
  const Mission m(grid_spec(400.0));
  const RouteMetrics r = evaluate(m, ids(m, {"s", "a", "c", "b", "d"}));
  const double t = 315.0 + kDiag;       // 456.42 s against 400 s
  const double viol = 1.0 - 400.0 / t;  // eq. 13: 0.12362
  EXPECT_NEAR(r.violation, viol, 1e-12);
  EXPECT_NEAR(r.violation, 0.1236166, 1e-6);
  // eq. 11, normalised: |t - 400| * (1 + 100 viol) / 400
  EXPECT_NEAR(r.cost, 0.5 * 7.0 / 8.0 + 0.5 * (t - 400.0) * (1.0 + 100.0 * viol) / 400.0, 1e-12);
  EXPECT_FALSE(r.feasible);
}

TEST(Metrics, CoefficientsAreConfigurable) {
  const Mission m(grid_spec());
  CostParams p;
  p.phi1 = 1.0;
  p.phi2 = 0.0;
  p.eta = 3.0;
  p.beta = 2.0;
  // 3 * 6 / (2 * 5) = 1.8
  EXPECT_NEAR(evaluate(m, ids(m, {"s", "a", "b", "d"}), p).cost, 1.8, 1e-12);
  p.phi1 = 0.0;
  p.phi2 = 1.0;
  p.normalise_route_cost = false;
  EXPECT_NEAR(evaluate(m, ids(m, {"s", "a", "b", "d"}), p).cost, 685.0, 1e-9);
}

TEST(Metrics, TransitLegsCountTravelOnlyAndNoWeight) {
  MissionSpec s = grid_spec();
  s.allow_transit = true;
  const Mission m(s);
  Route r = ids(m, {"s", "a", "b", "d"});
  r.transit = {1, 0, 0};  // pass s-a without its 10 s task
  const RouteMetrics x = evaluate(m, r);
  // 100 + 100 + 105 = 305 s; only t3 collected: 0.25
  EXPECT_DOUBLE_EQ(x.travel_time, 305.0);
  EXPECT_DOUBLE_EQ(x.weight, 0.25);
  EXPECT_EQ(x.tasks, 1);
  EXPECT_DOUBLE_EQ(x.distance, 300.0);
  EXPECT_TRUE(x.feasible);
}

TEST(Metrics, NodeTasksAreCollectedOnce) {
  const Mission m = testing::good_mission("node_tasks.json");
  const RouteMetrics r = evaluate(m, ids(m, {"1", "2", "3", "4"}));
  // legs 100 + 100 + 100 m at 1 m/s, waypoint 2's task 20 s: 320 s
  EXPECT_DOUBLE_EQ(r.travel_time, 320.0);
  // waypoint 2: 6/3 = 2, waypoint 3: 2/1 = 2
  EXPECT_DOUBLE_EQ(r.weight, 4.0);
  EXPECT_EQ(r.tasks, 2);
  EXPECT_TRUE(r.feasible);
}

TEST(Metrics, ClosedTourDoesNotCollectTheStartTwice) {
  MissionSpec s = grid_spec(1000.0, true);
  TaskSpec at_start;
  at_start.priority = 10;
  at_start.risk = 5;
  at_start.duration = 7;
  s.waypoints[0].task = at_start;
  const Mission m(s);
  const RouteMetrics r = evaluate(m, ids(m, {"s", "a", "b", "d", "s"}));
  // 7 (start task) + 110 + 100 + 105 + 223.61 (d-s)
  EXPECT_NEAR(r.travel_time, 7.0 + 315.0 + 223.60679774997897, 1e-9);
  // start 10/5 = 2, t1 2, t3 0.25
  EXPECT_DOUBLE_EQ(r.weight, 4.25);
  EXPECT_EQ(r.tasks, 3);
  EXPECT_TRUE(r.feasible);
}

TEST(Metrics, RouteWithAMissingEdgeTakesForever) {
  const Mission m(grid_spec());
  const RouteMetrics r = evaluate(m, ids(m, {"s", "b", "d"}));
  EXPECT_EQ(r.travel_time, kInfinity);
  EXPECT_FALSE(r.feasible);
}

TEST(Metrics, EvaluateAndValidateAgree) {
  const Mission m(grid_spec());
  for (const Route& r : {ids(m, {"s", "a", "b", "d"}), ids(m, {"s", "a", "c", "b", "d"}),
                         ids(m, {"s", "d"}), ids(m, {"s", "a", "d"})}) {
    const RouteMetrics x = evaluate(m, r);
    const ValidationReport v = validate(m, r);
    EXPECT_NEAR(x.travel_time, v.travel_time, 1e-9);
    EXPECT_NEAR(x.weight, v.weight, 1e-12);
    EXPECT_EQ(x.feasible, v.ok());
  }
}

}  // namespace
}  // namespace auvplan
