#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "auvplan/io/state_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/replan/replan.hpp"
#include "fixtures.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

MissionState parse(const std::string& text) { return state_from_json(json::parse(text), "<t>"); }

std::string input_error_path(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.path();
  }
  return "<no error>";
}

TEST(StateJson, ParsesEveryField) {
  const MissionState s = parse(R"({"format": "auvplan-state/1", "elapsed": 12.5,
    "visited": ["A", 2], "position": {"edge": {"from": 2, "to": "C", "fraction": 0.25}},
    "done": ["ab", {"edge": ["A", "B"]}, {"waypoint": "D"}], "cancelled": [{"task": "x"}],
    "added": [{"edge": ["B", "D"], "task": {"id": "bd", "priority": 3, "risk": 1}}],
    "changed": [{"task": "bc", "priority": 8}], "closed": [["A", "C"]],
    "slower": [{"edge": {"from": "A", "to": "D"}, "factor": 2}], "time_remaining": 300,
    "destination": "D"})");
  EXPECT_DOUBLE_EQ(s.elapsed, 12.5);
  ASSERT_EQ(s.visited.size(), 2u);
  EXPECT_EQ(s.visited[1], "2");
  ASSERT_TRUE(s.on_edge);
  EXPECT_EQ(s.on_edge->to, "C");
  EXPECT_DOUBLE_EQ(s.on_edge->fraction, 0.25);
  ASSERT_EQ(s.done.size(), 3u);
  EXPECT_EQ(s.done[0].kind, TaskRef::Kind::TaskId);
  EXPECT_EQ(s.done[1].kind, TaskRef::Kind::Edge);
  EXPECT_EQ(s.done[2].kind, TaskRef::Kind::Waypoint);
  EXPECT_EQ(s.done[2].path, "$.done[2]");
  EXPECT_EQ(s.added.at(0).task.id, "bd");
  EXPECT_DOUBLE_EQ(*s.changed.at(0).priority, 8.0);
  EXPECT_FALSE(s.changed.at(0).risk);
  EXPECT_EQ(s.closed.at(0).to, "C");
  EXPECT_DOUBLE_EQ(s.slower.at(0).factor, 2.0);
  EXPECT_DOUBLE_EQ(*s.time_remaining, 300.0);
  EXPECT_EQ(*s.destination, "D");
  // Round trip.
  const MissionState t = state_from_json(state_to_json(s), "<t2>");
  EXPECT_EQ(state_to_json(t), state_to_json(s));
}

TEST(StateJson, RejectsWithPath) {
  EXPECT_EQ(input_error_path([] { parse(R"({"format": "auvplan-state/1", "elapsd": 1})"); }),
            "$.elapsd");
  EXPECT_EQ(input_error_path([] { parse(R"({"format": "auvplan-state/2"})"); }), "$.format");
  EXPECT_EQ(input_error_path([] { parse(R"({"format": "auvplan-state/1", "elapsed": -1})"); }),
            "$.elapsed");
  EXPECT_EQ(input_error_path([] {
              parse(R"({"format": "auvplan-state/1", "position": {"at": "A", "edge": {}}})");
            }),
            "$.position");
  EXPECT_EQ(
      input_error_path([] {
        parse(
            R"({"format": "auvplan-state/1", "position": {"edge": {"from": "A", "to": "B", "fraction": 2}}})");
      }),
      "$.position.edge.fraction");
  EXPECT_EQ(input_error_path([] { parse(R"({"format": "auvplan-state/1", "closed": [["A"]]})"); }),
            "$.closed[0]");
  EXPECT_EQ(
      input_error_path([] {
        parse(R"({"format": "auvplan-state/1", "done": [{"edge": ["A", "B"], "task": "x"}]})");
      }),
      "$.done[0]");
  EXPECT_EQ(input_error_path(
                [] { parse(R"({"format": "auvplan-state/1", "changed": [{"task": "ab"}]})"); }),
            "$.changed[0]");
  EXPECT_EQ(
      input_error_path([] {
        parse(R"({"format": "auvplan-state/1", "slower": [{"edge": ["A", "B"], "factor": 0}]})");
      }),
      "$.slower[0].factor");
  EXPECT_EQ(input_error_path([] {
              parse(R"({"format": "auvplan-state/1", "time_available": 5, "time_remaining": 1})");
            }),
            "$.time_remaining");
}

class Resolve : public ::testing::Test {
 protected:
  Mission mission{testing::square_spec()};
  ResolvedState resolve(const std::string& text, std::optional<Route> previous = std::nullopt) {
    return resolve_state(mission, parse(text), previous);
  }
  NodeIndex id(const char* s) const { return mission.find(s); }
};

TEST_F(Resolve, UnknownIdsNameTheirPath) {
  EXPECT_EQ(
      input_error_path([&] {
        resolve(R"({"format": "auvplan-state/1", "position": {"at": "Z"}, "visited": ["A", "Z"]})");
      }),
      "$.position.at");
  EXPECT_EQ(
      input_error_path([&] { resolve(R"({"format": "auvplan-state/1", "done": ["nope"]})"); }),
      "$.done[0]");
  EXPECT_EQ(input_error_path([&] {
              resolve(R"({"format": "auvplan-state/1", "done": [{"edge": ["D", "C"]}]})");
            }),
            "$.done[0]");  // D-C has no task
  EXPECT_EQ(input_error_path(
                [&] { resolve(R"({"format": "auvplan-state/1", "closed": [["B", "D"]]})"); }),
            "$.closed[0]");  // no such edge
  EXPECT_EQ(
      input_error_path([&] {
        resolve(
            R"({"format": "auvplan-state/1", "added": [{"edge": ["A", "B"], "task": {"priority": 1, "risk": 1}}]})");
      }),
      "$.added[0].edge");  // A-B already has a task
  EXPECT_EQ(input_error_path(
                [&] { resolve(R"({"format": "auvplan-state/1", "visited": ["A", "D", "B"]})"); }),
            "$.visited[2]");  // no edge D-B
  EXPECT_EQ(
      input_error_path([&] { resolve(R"({"format": "auvplan-state/1", "visited": ["B"]})"); }),
      "$.visited[0]");  // not the start
  EXPECT_EQ(input_error_path(
                [&] { resolve(R"({"format": "auvplan-state/1", "position": {"at": "B"}})"); }),
            "$.visited");  // executed part unknown
  EXPECT_EQ(input_error_path([&] {
              resolve(R"({"format": "auvplan-state/1", "changed": [{"task": "ab", "risk": 0}]})");
            }),
            "$.changed[0].risk");
  // A task the updated mission would refuse names the state, not the mission's own spec
  // ("<square>: $.edges[5].task.priority" before).
  try {
    resolve(R"({"format": "auvplan-state/1", "added": [{"edge": ["B", "D"], "task": )"
            R"({"priority": 5e13, "risk": 2}}]})");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "<t>: $.added[0].task.priority: priority / risk = 25000000000000 exceeds "
              "1000000000000 (priority 50000000000000, risk 2)");
  }
  // So does a budget that overflows ("<square>: $.time_available: must be a finite number").
  EXPECT_EQ(input_error_path([&] {
              resolve(R"({"format": "auvplan-state/1", "elapsed": 1.7e308, "time_remaining": )"
                      R"(1.7e308})");
            }),
            "$.time_remaining");
}

TEST_F(Resolve, AtStartNothingChangedIsTheMission) {
  const ResolvedState r = resolve(R"({"format": "auvplan-state/1"})");
  EXPECT_EQ(r.current, id("A"));
  EXPECT_EQ(r.prefix.nodes, std::vector<NodeIndex>{id("A")});
  EXPECT_DOUBLE_EQ(r.time_left, 1000.0);
  EXPECT_EQ(r.residual->edges().size(), 5u);
  EXPECT_FALSE(r.finished);
}

TEST_F(Resolve, OnEdgeFinishesTheEdgeFirst) {
  // A-B is 100 m at 1 m/s plus a 10 s task: 110 s; 40% done => 66 s more.
  const ResolvedState r = resolve(R"({"format": "auvplan-state/1", "elapsed": 50,
      "position": {"edge": {"from": "A", "to": "B", "fraction": 0.4}}})");
  EXPECT_EQ(r.current, id("B"));
  EXPECT_DOUBLE_EQ(r.elapsed_at_current, 50.0 + 66.0);
  EXPECT_DOUBLE_EQ(r.time_left, 1000.0 - 116.0);
  EXPECT_EQ(r.prefix.nodes, (std::vector<NodeIndex>{id("A"), id("B")}));
  // A is visited: all its edges are gone; B-C and D-C remain.
  EXPECT_FALSE(r.residual->has_edge(id("A"), id("C")));
  EXPECT_FALSE(r.residual->has_edge(id("A"), id("D")));
  EXPECT_TRUE(r.residual->has_edge(id("B"), id("C")));
  EXPECT_TRUE(r.residual->has_edge(id("D"), id("C")));
  EXPECT_EQ(r.residual->start(), id("B"));
}

TEST_F(Resolve, DoneAndCancelledTasksEarnNothingButEdgesStay) {
  const ResolvedState r = resolve(
      R"({"format": "auvplan-state/1", "done": ["ac"], "cancelled": [{"edge": ["B", "C"]}]})");
  EXPECT_TRUE(r.residual->has_edge(id("A"), id("C")));
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("A"), id("C")), 0.0);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("B"), id("C")), 0.0);
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("B"), id("C")), 100.0);  // no task time either
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("A"), id("B")), 2.0);
  // The updated mission still knows them (the executed part may have earned them).
  EXPECT_DOUBLE_EQ(r.updated->edge_weight(id("A"), id("C")), 1.0);
}

TEST_F(Resolve, AddedTasksOnExistingAndNewEdges) {
  const ResolvedState r = resolve(R"({"format": "auvplan-state/1", "added": [
      {"edge": ["D", "C"], "task": {"id": "dc", "priority": 5, "risk": 2, "duration": 7}},
      {"edge": ["B", "D"], "task": {"priority": 3, "risk": 1}}]})");
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("D"), id("C")), 2.5);
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("D"), id("C")), 107.0);
  ASSERT_TRUE(r.residual->has_edge(id("B"), id("D")));
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("B"), id("D")), 3.0);
  EXPECT_NEAR(r.residual->leg_time(id("B"), id("D")), std::sqrt(2.0) * 100.0, 1e-9);
}

TEST_F(Resolve, ChangedTasksClosedAndSlowerEdges) {
  const ResolvedState r = resolve(R"({"format": "auvplan-state/1",
      "changed": [{"task": "bc", "priority": 12, "duration": 5}, {"edge": ["A", "B"], "risk": 4}],
      "closed": [["A", "C"]], "slower": [{"edge": ["D", "C"], "factor": 1.5}]})");
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("B"), id("C")), 4.0);
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("B"), id("C")), 105.0);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("A"), id("B")), 1.0);
  EXPECT_FALSE(r.residual->has_edge(id("A"), id("C")));
  EXPECT_TRUE(r.updated->has_edge(id("A"), id("C")));
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("D"), id("C")), 150.0);
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("C"), id("D")), 150.0);
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("A"), id("B")), 110.0);  // untouched
}

TEST_F(Resolve, NewBudgetAndDestination) {
  const ResolvedState a =
      resolve(R"({"format": "auvplan-state/1", "elapsed": 10, "time_available": 400})");
  EXPECT_DOUBLE_EQ(a.time_left, 390.0);
  EXPECT_DOUBLE_EQ(a.residual->time_available(), 390.0);
  const ResolvedState b =
      resolve(R"({"format": "auvplan-state/1", "elapsed": 10, "time_remaining": 250,
      "destination": "D"})");
  EXPECT_DOUBLE_EQ(b.time_left, 250.0);
  EXPECT_EQ(b.residual->destination(), id("D"));
  EXPECT_EQ(
      input_error_path([&] {
        resolve(R"({"format": "auvplan-state/1", "visited": ["A", "D", "C"], "destination": "D"})");
      }),
      "$.destination");
  // Back to the start: the rest becomes a closed tour.
  const ResolvedState c =
      resolve(R"({"format": "auvplan-state/1", "visited": ["A", "D"], "destination": "A"})");
  EXPECT_EQ(c.residual->destination(), id("A"));
  EXPECT_FALSE(c.residual->has_edge(id("D"), id("A")));  // flown already
  EXPECT_TRUE(c.residual->has_edge(id("C"), id("A")));
}

TEST_F(Resolve, ExecutedPartFromThePreviousRoute) {
  const Route previous{{id("A"), id("D"), id("C")}, {}};
  const ResolvedState r =
      resolve(R"({"format": "auvplan-state/1", "position": {"at": "D"}})", previous);
  EXPECT_EQ(r.prefix.nodes, (std::vector<NodeIndex>{id("A"), id("D")}));
  const ResolvedState f =
      resolve(R"({"format": "auvplan-state/1", "position": {"at": "C"}})", previous);
  EXPECT_TRUE(f.finished);
}

}  // namespace
}  // namespace auvplan
