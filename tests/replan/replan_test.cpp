#include "auvplan/replan/replan.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "auvplan/eval/validator.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/model/errors.hpp"
#include "fixtures.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

MissionState parse(const std::string& text) { return state_from_json(json::parse(text), "<t>"); }

ReplanOptions repair_only() {
  ReplanOptions o;
  o.planner = "repair";
  return o;
}

TEST(Replan, SquareClosedDiagonalGoesRound) {
  const Mission m(testing::square_spec());
  const auto A = m.find("A"), B = m.find("B"), C = m.find("C"), D = m.find("D");
  // Planned A-C directly; A-C is closed before leaving: the best is A-B-C (weight 4) with
  // 230 s, A-D-C weighs 1.
  const Route previous{{A, C}, {}};
  const ReplanResult r =
      replan(m, parse(R"({"format": "auvplan-state/1", "closed": [["A", "C"]]})"), previous,
             StopCondition{}, repair_only());
  ASSERT_TRUE(r.feasible) << r.residual_report.summary();
  EXPECT_EQ(r.route.nodes, (std::vector<NodeIndex>{A, B, C}));
  EXPECT_DOUBLE_EQ(r.planned_weight, 4.0);
  EXPECT_DOUBLE_EQ(r.planned_finish, 230.0);
  (void)D;
}

TEST(Replan, TightBudgetFallsBackToWhatFits) {
  const Mission m(testing::square_spec());
  const auto A = m.find("A"), D = m.find("D"), C = m.find("C");
  // 210 s left: A-B-C needs 230 s, A-D-C 200 s.
  const ReplanResult r = replan(
      m, parse(R"({"format": "auvplan-state/1", "closed": [["A", "C"]], "time_available": 210})"),
      Route{{A, m.find("B"), C}, {}}, StopCondition{}, repair_only());
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.route.nodes, (std::vector<NodeIndex>{A, D, C}));
  EXPECT_DOUBLE_EQ(r.planned_weight, 1.0);
}

TEST(Replan, NothingFitsIsReportedNotThrown) {
  const Mission m(testing::square_spec());
  const ReplanResult r = replan(m, parse(R"({"format": "auvplan-state/1", "time_available": 50})"),
                                std::nullopt, StopCondition{}, repair_only());
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.residual_report.violates(Criterion::OverTime));
}

TEST(Replan, ASlowDownToInfinityIsBadInputNotABrokenRoute) {
  // The flown edge A-B made infinitely slow used to break the stitched route (InternalError;
  // in the service, every later request on the mission answered 500).
  const Mission m(testing::square_spec());
  const auto A = m.find("A"), B = m.find("B"), C = m.find("C");
  try {
    (void)replan(m, parse(R"({"format": "auvplan-state/1", "visited": ["A", "B"],
                           "slower": [{"edge": ["A", "B"], "factor": 1e308}]})"),
                 Route{{A, B, C}, {}}, StopCondition{}, repair_only());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.slower[0].edge");
    EXPECT_NE(std::string(e.what()).find("makes its transit time infinite"), std::string::npos)
        << e.what();
  }
}

TEST(Replan, FinishedMissionKeepsItsRoute) {
  const Mission m(testing::square_spec());
  const ReplanResult r = replan(
      m, parse(R"({"format": "auvplan-state/1", "visited": ["A", "B", "C"], "elapsed": 300})"),
      std::nullopt, StopCondition{}, repair_only());
  EXPECT_TRUE(r.state.finished);
  EXPECT_EQ(r.route.nodes.size(), 3u);
  EXPECT_DOUBLE_EQ(r.collected_weight, 4.0);
}

TEST(Replan, ResultJsonReadsBackAsThePreviousRoute) {
  const Mission m(testing::random_spec(3, 20, 0.5, 0.8, 6000));
  const ReplanResult r = replan(m, parse(R"({"format": "auvplan-state/1"})"), std::nullopt,
                                StopCondition{}, repair_only());
  const json doc = replan_result_to_json(r, 1);
  EXPECT_EQ(route_from_json(doc, m, "<doc>").nodes, r.route.nodes);
  EXPECT_EQ(doc["replan"]["feasible"], true);
}

// Flies the route a few legs, makes random changes, re-plans: the new plan always passes
// the validator on the residual mission, keeps the executed part, never re-uses a visited
// waypoint or a closed edge, and earns nothing from done tasks.
RC_GTEST_PROP(ReplanProperty, RandomMidMissionStates, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1000000);
  const int n = *rc::gen::inRange(6, 26);
  const Mission m(testing::random_spec(seed, n, 0.6, 0.7, 9000));
  const ReplanResult first = replan(m, parse(R"({"format": "auvplan-state/1"})"), std::nullopt,
                                    StopCondition{}, repair_only());
  RC_ASSERT(first.feasible);
  RC_ASSERT(validate(m, first.route).ok());
  const Route& plan = first.route;
  const std::size_t legs_done = *rc::gen::inRange<std::size_t>(0, plan.legs());
  json state = {{"format", "auvplan-state/1"}};
  json visited = json::array();
  for (std::size_t k = 0; k <= legs_done; ++k) visited.push_back(m.waypoint(plan.nodes[k]).id);
  state["visited"] = visited;
  state["elapsed"] = *rc::gen::inRange(0, 4000);
  Rng rng(seed);
  json closed = json::array();
  std::set<std::pair<NodeIndex, NodeIndex>> closed_set;
  for (int c = 0; c < 3; ++c) {
    const auto& e = m.edge(static_cast<EdgeIndex>(rng.below(m.edges().size())));
    closed.push_back({m.waypoint(e.a).id, m.waypoint(e.b).id});
    closed_set.insert({e.a, e.b});
  }
  state["closed"] = closed;
  json done = json::array();
  std::set<std::pair<NodeIndex, NodeIndex>> done_set;
  for (const auto& e : m.edges()) {
    if (e.has_task && rng.chance(0.2)) {
      done.push_back({{"edge", {m.waypoint(e.a).id, m.waypoint(e.b).id}}});
      done_set.insert({e.a, e.b});
    }
  }
  state["done"] = done;
  state["slower"] = json::array({{{"edge", closed[0]}, {"factor", 1.7}}});
  const ReplanResult r =
      replan(m, state_from_json(state, "<rc>"), plan, StopCondition{}, repair_only());
  RC_ASSERT(validate(*r.state.residual, r.residual_route).ok() == r.feasible);
  RC_ASSERT(
      std::equal(r.state.prefix.nodes.begin(), r.state.prefix.nodes.end(), r.route.nodes.begin()));
  if (r.state.finished) return;
  // The warm start was feasible before the changes, so when nothing fits now it must be the
  // budget (elapsed time), never a structural problem.
  if (!r.feasible) {
    RC_ASSERT(r.residual_report.violates(Criterion::OverTime) ||
              r.residual_report.violates(Criterion::WrongEnd) ||
              r.residual_report.violates(Criterion::Empty));
    return;
  }
  const ValidationReport whole = validate(*r.state.updated, r.route);
  for (const auto& v : whole.violations) RC_ASSERT(v.criterion == Criterion::OverTime);
  double w = 0.0;
  for (std::size_t k = 1; k < r.residual_route.nodes.size(); ++k) {
    const NodeIndex a = std::min(r.residual_route.nodes[k - 1], r.residual_route.nodes[k]);
    const NodeIndex b = std::max(r.residual_route.nodes[k - 1], r.residual_route.nodes[k]);
    RC_ASSERT(closed_set.count({a, b}) == 0u);
    if (done_set.count({a, b}) == 0u) w += m.edge_weight(a, b);
  }
  RC_ASSERT(std::abs(w - r.planned_weight) < 1e-9);
}

}  // namespace
}  // namespace auvplan
