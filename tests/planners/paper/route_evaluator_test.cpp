#include "auvplan/planners/paper/route_evaluator.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/planners/paper/priority_decoder.hpp"
#include "planners/paper/test_missions.hpp"

namespace auvplan {
namespace {

TEST(RouteEvaluator, HandComputedCost) {
  // 1 -(1000 m)- 2 -(1000 m)- 3 on the test grid at 2 m/s; tasks: edge 0 (rho 1, xi 1, 0 s),
  // edge 1 (rho 2, xi 2, 60 s). T = 500 + 500 + 60 = 1060 s of 2000 s available.
  const Mission m(testing::graph_spec(3, {{1, 2}, {2, 3}}, 1, 3, 2000.0));
  RouteEvaluator ev(m, CostParams{});
  const std::vector<NodeIndex> route{0, 1, 2};
  const CandidateScore s = ev.score(route);
  EXPECT_NEAR(s.travel_time, 1060.0, 1e-9);
  // eq. 14: (1 + 2) / (1 + 2) = 1; eq. 11 normalised: |1060 - 2000| / 2000 = 0.47.
  EXPECT_NEAR(s.cost, 0.5 * 1.0 + 0.5 * 0.47, 1e-12);
  EXPECT_TRUE(s.feasible);
  EXPECT_EQ(s.defects, 0);
}

TEST(RouteEvaluator, LateRoutesPayEquation13) {
  const Mission m(testing::graph_spec(3, {{1, 2}, {2, 3}}, 1, 3, 1000.0));
  RouteEvaluator ev(m, CostParams{});
  const CandidateScore s = ev.score(std::vector<NodeIndex>{0, 1, 2});
  EXPECT_FALSE(s.feasible);
  EXPECT_TRUE(s.structurally_valid());
  const double viol = 1.0 - 1000.0 / 1060.0;
  EXPECT_NEAR(s.cost, 0.5 + 0.5 * (60.0 / 1000.0) * (1.0 + 100.0 * viol), 1e-12);
}

TEST(RouteEvaluator, CountsStructuralDefects) {
  const Mission m(testing::graph_spec(4, {{1, 2}, {2, 3}, {3, 4}}));
  RouteEvaluator ev(m, CostParams{});
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0, 2, 3}).defects, 1);           // missing edge 1-3
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0, 1, 0, 1, 2, 3}).defects, 1);  // repeated node
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{1, 2, 3}).defects, 1);           // wrong start
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0, 1, 2}).defects, 1);           // wrong end
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0}).defects, 2);                 // too short, wrong end
  const CandidateScore broken = ev.score(std::vector<NodeIndex>{0, 2, 3});
  EXPECT_GE(broken.cost, kStructuralPenalty);
  EXPECT_FALSE(broken.feasible);
}

TEST(RouteEvaluator, ClosedTourOfThreeRepeatsItsEdge) {
  const Mission m(testing::graph_spec(3, {{1, 2}, {2, 3}, {1, 3}}, 1, 1));
  RouteEvaluator ev(m, CostParams{});
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0, 1, 0}).defects, 1);
  EXPECT_EQ(ev.score(std::vector<NodeIndex>{0, 1, 2, 0}).defects, 0);
}

// The fast evaluator must agree with evaluate()/validate() on every decoded route.
TEST(RouteEvaluator, AgreesWithEvaluateAndValidate) {
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    testing::RandomMissionOptions o;
    o.nodes = 15;
    o.edges = 50;
    o.closed = seed % 2 == 0;
    o.node_tasks = seed % 3 == 0;
    o.transit_share = seed % 4 == 0 ? 0.3 : 0.0;
    o.time_available = 6000.0 + 2000.0 * static_cast<double>(seed % 5);
    const Mission m(testing::random_spec(seed, o));
    CostParams params;
    params.gamma = 10.0 * static_cast<double>(seed % 4);
    params.phi1 = 0.3;
    params.phi2 = 0.7;
    RouteEvaluator ev(m, params);
    PriorityDecoder decoder(m);
    Rng rng(seed);
    std::vector<double> u(m.size());
    std::vector<NodeIndex> route;
    int checked = 0;
    for (int draw = 0; draw < 60; ++draw) {
      for (double& x : u) x = rng.uniform(-100, 100);
      decoder.decode(u, route);
      const CandidateScore s = ev.score(route);
      const Route r{route, {}};
      const ValidationReport report = validate(m, r);
      EXPECT_EQ(s.feasible, report.ok()) << report.summary();
      if (!s.structurally_valid()) continue;
      const RouteMetrics metrics = evaluate(m, r, params);
      EXPECT_NEAR(s.travel_time, metrics.travel_time, 1e-6);
      EXPECT_NEAR(s.cost, metrics.cost, 1e-9 * std::max(1.0, metrics.cost));
      ++checked;
    }
    EXPECT_GT(checked, 0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace auvplan
