// The independent validator: one test per feasibility criterion of Fig. 4, closed tours and
// the time tolerance.

#include "auvplan/eval/validator.hpp"

#include <gtest/gtest.h>

#include "eval/test_missions.hpp"

namespace auvplan {
namespace {

using testing::grid_spec;
using testing::ids;

std::vector<Criterion> criteria(const ValidationReport& r) {
  std::vector<Criterion> out;
  for (const auto& v : r.violations) out.push_back(v.criterion);
  return out;
}

using C = std::vector<Criterion>;

TEST(Validator, AcceptsAValidRoute) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"s", "a", "c", "b", "d"}));
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.summary(), "ok");
}

TEST(Validator, WrongStart) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"a", "d"}));
  EXPECT_EQ(criteria(r), C{Criterion::WrongStart});
  EXPECT_NE(r.summary().find("starts at \"a\", not at the start \"s\""), std::string::npos);
}

TEST(Validator, WrongEnd) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"s", "a"}));
  EXPECT_EQ(criteria(r), C{Criterion::WrongEnd});
  EXPECT_NE(r.summary().find("ends at \"a\""), std::string::npos);
}

TEST(Validator, MissingEdgeIsReportedWithoutAnUndefinedOverTime) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"s", "b", "d"}));  // no edge s-b
  EXPECT_EQ(criteria(r), C{Criterion::MissingEdge});
  EXPECT_NE(r.summary().find("\"s\"-\"b\""), std::string::npos);
}

TEST(Validator, RepeatedNode) {
  const Mission m(grid_spec());
  // a twice, over five distinct edges s-a, a-b, b-c, c-a, a-d
  const auto r = validate(m, ids(m, {"s", "a", "b", "c", "a", "d"}));
  EXPECT_EQ(criteria(r), C{Criterion::RepeatedNode});
  EXPECT_NE(r.summary().find("\"a\" visited more than once"), std::string::npos);
}

TEST(Validator, RepeatedEdge) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"s", "a", "b", "a", "d"}));
  EXPECT_EQ(criteria(r), (C{Criterion::RepeatedNode, Criterion::RepeatedEdge}));
  EXPECT_TRUE(r.violates(Criterion::RepeatedEdge));
}

TEST(Validator, ClosedTourThereAndBackRepeatsItsEdge) {
  const Mission m(grid_spec(1000.0, true));
  const auto r = validate(m, ids(m, {"s", "a", "s"}));
  EXPECT_EQ(criteria(r), C{Criterion::RepeatedEdge});
}

TEST(Validator, ClosedTourIsAccepted) {
  const Mission m(grid_spec(1000.0, true));
  const auto r = validate(m, ids(m, {"s", "a", "c", "b", "d", "s"}));
  EXPECT_TRUE(r.ok()) << r.summary();
  // 110 + 100 + 141.42 + 105 + 223.61
  EXPECT_NEAR(r.travel_time, 315.0 + 141.42135623730951 + 223.60679774997897, 1e-9);
}

TEST(Validator, ReturningToTheStartOfAnOpenMissionIsARepeat) {
  const Mission m(grid_spec());
  const auto r = validate(m, ids(m, {"s", "a", "c", "b", "d", "s"}));
  EXPECT_EQ(criteria(r), (C{Criterion::WrongEnd, Criterion::RepeatedNode}));
}

TEST(Validator, OverTime) {
  const Mission m(grid_spec(400.0));
  const auto r = validate(m, ids(m, {"s", "a", "c", "b", "d"}));
  EXPECT_EQ(criteria(r), C{Criterion::OverTime});
  EXPECT_NE(r.summary().find("456.4 s exceeds the 400.0 s"), std::string::npos) << r.summary();
}

TEST(Validator, TransitNotAllowed) {
  const Mission m(grid_spec());
  Route route = ids(m, {"s", "a", "b", "d"});
  route.transit = {0, 0, 1};
  const auto r = validate(m, route);
  EXPECT_EQ(criteria(r), C{Criterion::TransitNotAllowed});
  // the transit leg's 5 s task and its weight are not counted either way
  EXPECT_DOUBLE_EQ(r.travel_time, 310.0);
  EXPECT_DOUBLE_EQ(r.weight, 2.0);
}

TEST(Validator, TransitAllowed) {
  MissionSpec s = grid_spec();
  s.allow_transit = true;
  const Mission m(s);
  Route route = ids(m, {"s", "a", "b", "d"});
  route.transit = {0, 0, 1};
  const auto r = validate(m, route);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_DOUBLE_EQ(r.travel_time, 310.0);
}

TEST(Validator, TransitFlagsMustMatchTheLegs) {
  MissionSpec s = grid_spec();
  s.allow_transit = true;
  const Mission m(s);
  Route route = ids(m, {"s", "a", "b", "d"});
  route.transit = {0, 1};
  EXPECT_TRUE(validate(m, route).violates(Criterion::TransitNotAllowed));
}

TEST(Validator, TimeToleranceIsRelativeAndTiny) {
  // s-a-b-d takes exactly 315 s.
  EXPECT_TRUE(
      validate(Mission(grid_spec(315.0)), ids(Mission(grid_spec()), {"s", "a", "b", "d"})).ok());
  // Round-off below the relative 1e-9 tolerance never flips feasibility...
  const Mission just_under(grid_spec(315.0 * (1.0 - 1e-12)));
  EXPECT_TRUE(validate(just_under, ids(just_under, {"s", "a", "b", "d"})).ok());
  // ...but a real shortfall (0.03 ms of 315 s) does.
  const Mission under(grid_spec(315.0 * (1.0 - 1e-7)));
  EXPECT_EQ(criteria(validate(under, ids(under, {"s", "a", "b", "d"}))), C{Criterion::OverTime});
}

TEST(Validator, EmptyShortAndUnknownRoutes) {
  const Mission m(grid_spec());
  EXPECT_EQ(criteria(validate(m, Route{})), C{Criterion::Empty});
  EXPECT_EQ(criteria(validate(m, ids(m, {"s"}))), (C{Criterion::Empty, Criterion::WrongEnd}));
  Route bad;
  bad.nodes = {0, 99};
  EXPECT_EQ(criteria(validate(m, bad)), C{Criterion::UnknownWaypoint});
  bad.nodes = {0, -1};
  EXPECT_EQ(criteria(validate(m, bad)), C{Criterion::UnknownWaypoint});
}

TEST(Validator, ReportsEveryViolatedCriterionAtOnce) {
  const Mission m(grid_spec(100.0));
  // wrong start (a), repeated a and a-b, over time, wrong end (b)
  const auto r = validate(m, ids(m, {"a", "b", "a", "b"}));
  EXPECT_TRUE(r.violates(Criterion::WrongStart));
  EXPECT_TRUE(r.violates(Criterion::WrongEnd));
  EXPECT_TRUE(r.violates(Criterion::RepeatedNode));
  EXPECT_TRUE(r.violates(Criterion::RepeatedEdge));
  EXPECT_TRUE(r.violates(Criterion::OverTime));
}

TEST(Validator, CriterionNames) {
  EXPECT_STREQ(to_string(Criterion::OverTime), "over-time");
  EXPECT_STREQ(to_string(Criterion::RepeatedEdge), "repeated-edge");
  EXPECT_STREQ(to_string(Criterion::TransitNotAllowed), "transit-not-allowed");
}

}  // namespace
}  // namespace auvplan
