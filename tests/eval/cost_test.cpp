// eq. 10-14 with numbers worked out by hand.

#include "auvplan/eval/cost.hpp"

#include <gtest/gtest.h>

namespace auvplan {
namespace {

TEST(Violation, Eq13) {
  // 1 - 3600 / 7200 = 0.5
  EXPECT_DOUBLE_EQ(violation(7200.0, 3600.0), 0.5);
  // 1 - 3600 / 4000 = 0.1
  EXPECT_DOUBLE_EQ(violation(4000.0, 3600.0), 0.1);
  // on time or early: max(1 - 2, 0) = 0
  EXPECT_DOUBLE_EQ(violation(1800.0, 3600.0), 0.0);
  EXPECT_DOUBLE_EQ(violation(3600.0, 3600.0), 0.0);
  // an empty route takes no time and violates nothing
  EXPECT_DOUBLE_EQ(violation(0.0, 3600.0), 0.0);
}

TEST(TaskCost, Eq14) {
  CostParams p;  // eta = beta = 1
  // sum xi = 6, sum rho = 9: 6 / 9
  EXPECT_DOUBLE_EQ(task_cost(6.0, 9.0, p), 6.0 / 9.0);
  p.eta = 2.0;
  p.beta = 4.0;
  // (2 * 3.5) / (4 * 8) = 7 / 32 = 0.21875
  EXPECT_DOUBLE_EQ(task_cost(3.5, 8.0, p), 0.21875);
  // nothing collected: 0/0 in the paper, a large constant here
  EXPECT_DOUBLE_EQ(task_cost(0.0, 0.0, p), 1e6);
}

TEST(RouteCost, Eq11NormalisedByTimeAvailable) {
  CostParams p;  // gamma = 100, normalised
  // early: |3000 - 3600| * (1 + 100 * 0) / 3600 = 600 / 3600 = 1/6
  EXPECT_DOUBLE_EQ(route_cost(3000.0, 3600.0, p), 1.0 / 6.0);
  // late: Viol = 0.1, |4000 - 3600| * (1 + 100 * 0.1) = 400 * 11 = 4400; / 3600
  EXPECT_NEAR(route_cost(4000.0, 3600.0, p), 4400.0 / 3600.0, 1e-12);
  // exactly on time costs nothing
  EXPECT_DOUBLE_EQ(route_cost(3600.0, 3600.0, p), 0.0);
}

TEST(RouteCost, Eq12InSecondsWhenNotNormalised) {
  CostParams p;
  p.normalise_route_cost = false;
  EXPECT_DOUBLE_EQ(route_cost(3000.0, 3600.0, p), 600.0);
  EXPECT_NEAR(route_cost(4000.0, 3600.0, p), 4400.0, 1e-9);
  p.gamma = 10.0;
  // 400 * (1 + 10 * 0.1) = 800
  EXPECT_NEAR(route_cost(4000.0, 3600.0, p), 800.0, 1e-9);
}

TEST(TotalCost, Eq10) {
  CostParams p;  // phi1 = phi2 = 0.5
  // 0.5 * (6 / 9) + 0.5 * (600 / 3600) = 1/3 + 1/12 = 5/12
  EXPECT_NEAR(total_cost(6.0, 9.0, 3000.0, 3600.0, p), 5.0 / 12.0, 1e-15);
  p.phi1 = 0.2;
  p.phi2 = 0.8;
  // 0.2 * (6 / 9) + 0.8 * (4400 / 3600) = 0.133333 + 0.977778 = 1.111111
  EXPECT_NEAR(total_cost(6.0, 9.0, 4000.0, 3600.0, p), 0.2 * 6.0 / 9.0 + 0.8 * 4400.0 / 3600.0,
              1e-12);
  EXPECT_NEAR(total_cost(6.0, 9.0, 4000.0, 3600.0, p), 1.1111111111111112, 1e-12);
}

TEST(CostParams, DefaultsAreTheDocumentedOnes) {
  const CostParams p;
  EXPECT_EQ(p.phi1, 0.5);
  EXPECT_EQ(p.phi2, 0.5);
  EXPECT_EQ(p.eta, 1.0);
  EXPECT_EQ(p.beta, 1.0);
  EXPECT_EQ(p.gamma, 100.0);
  EXPECT_TRUE(p.normalise_route_cost);
}

}  // namespace
}  // namespace auvplan
