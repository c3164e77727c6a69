#include "auvplan/replan/events.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "auvplan/io/state_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/replan/replan.hpp"
#include "fixtures.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

class Events : public ::testing::Test {
 protected:
  Mission mission{testing::square_spec()};
  MissionState state;
  void apply(const char* text) {
    apply_event(state, event_from_json(json::parse(text), "<event>"), mission, "<event>");
  }
  std::string error_path(const char* text) {
    MissionState copy = state;
    try {
      apply_event(copy, event_from_json(json::parse(text), "<event>"), mission, "<event>");
      resolve_state(mission, copy);
    } catch (const InputError& e) {
      return e.path();
    }
    return "<no error>";
  }
  NodeIndex id(const char* s) const { return mission.find(s); }
};

TEST_F(Events, PositionAtWaypointsAndOnEdges) {
  apply(
      R"({"type": "position", "elapsed": 20, "edge": {"from": "A", "to": "B", "fraction": 0.5}})");
  EXPECT_EQ(state.visited, (std::vector<std::string>{"A"}));
  ASSERT_TRUE(state.on_edge);
  EXPECT_DOUBLE_EQ(state.elapsed, 20.0);
  EXPECT_EQ(resolve_state(mission, state).current, id("B"));
  apply(R"({"type": "position", "elapsed": 120, "at": "B"})");
  EXPECT_EQ(state.visited, (std::vector<std::string>{"A", "B"}));
  EXPECT_FALSE(state.on_edge);
  EXPECT_EQ(*state.at, "B");
  apply(R"({"type": "position", "at": "B"})");  // a repeated fix changes nothing
  EXPECT_EQ(state.visited.size(), 2u);
  EXPECT_EQ(error_path(R"({"type": "position", "at": "D"})"), "$.at");  // no edge B-D
  EXPECT_EQ(error_path(R"({"type": "position", "edge": {"from": "D", "to": "C"}})"),
            "$.edge.from");                                             // no edge B-D either
  EXPECT_EQ(error_path(R"({"type": "position", "at": "A"})"), "$.at");  // visited twice
  EXPECT_EQ(error_path(R"({"type": "position", "elapsed": 5, "at": "C"})"), "$.elapsed");
}

TEST_F(Events, EveryTaskAndEdgeEvent) {
  apply(R"({"type": "task_done", "task": "ab"})");
  apply(R"({"type": "task_cancelled", "task": {"edge": ["B", "C"]}})");
  apply(R"({"type": "task_added", "edge": ["D", "C"], "task": {"priority": 6, "risk": 2}})");
  apply(R"({"type": "task_changed", "task": "ad", "priority": 5, "risk": 2})");
  apply(R"({"type": "edge_closed", "edge": ["A", "C"]})");
  apply(R"({"type": "edge_slower", "edge": ["A", "D"], "factor": 3})");
  apply(R"({"type": "time", "elapsed": 10, "time_remaining": 500})");
  apply(R"({"type": "destination", "destination": "D"})");
  ASSERT_EQ(state.done.size(), 1u);
  ASSERT_EQ(state.cancelled.size(), 1u);
  ASSERT_EQ(state.added.size(), 1u);
  ASSERT_EQ(state.changed.size(), 1u);
  ASSERT_EQ(state.closed.size(), 1u);
  ASSERT_EQ(state.slower.size(), 1u);
  EXPECT_DOUBLE_EQ(*state.time_available, 510.0);
  const ResolvedState r = resolve_state(mission, state);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("A"), id("B")), 0.0);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("B"), id("C")), 0.0);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("D"), id("C")), 3.0);
  EXPECT_DOUBLE_EQ(r.residual->edge_weight(id("A"), id("D")), 2.5);
  EXPECT_FALSE(r.residual->has_edge(id("A"), id("C")));
  EXPECT_DOUBLE_EQ(r.residual->leg_time(id("A"), id("D")), 300.0);
  EXPECT_DOUBLE_EQ(r.time_left, 500.0);
  EXPECT_EQ(r.residual->destination(), id("D"));
  // The state survives its JSON form (the service stores it after every event).
  const MissionState back = state_from_json(state_to_json(state), "<stored>");
  EXPECT_EQ(state_to_json(back), state_to_json(state));
}

TEST_F(Events, EdgeEventsAreCheckedInTheirOrderAgainstTheMissionAsChanged) {
  // B-D is no edge of the square: a task added on it makes one, which later events can
  // slow and close (each event was checked alone against the original mission before).
  apply(R"({"type": "task_added", "edge": ["B", "D"], "task": {"priority": 6, "risk": 2}})");
  apply(R"({"type": "edge_slower", "edge": ["D", "B"], "factor": 2})");
  apply(R"({"type": "edge_closed", "edge": ["B", "D"]})");
  const ResolvedState r = resolve_state(mission, state);
  EXPECT_TRUE(r.updated->has_edge(id("B"), id("D")));
  EXPECT_FALSE(r.residual->has_edge(id("B"), id("D")));
  // A closed edge is gone: it cannot be closed again, slowed or given a task.
  apply(R"({"type": "edge_closed", "edge": ["D", "C"]})");
  auto message = [&](const char* text) {
    MissionState copy = state;
    try {
      apply_event(copy, event_from_json(json::parse(text), "request body"), mission,
                  "request body");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(message(R"({"type": "edge_slower", "edge": ["C", "D"], "factor": 2})"),
            R"(request body: $.edge: edge "C"-"D" was closed by an earlier event; it cannot be )"
            "slowed");
  EXPECT_EQ(message(R"({"type": "edge_closed", "edge": ["D", "C"]})"),
            R"(request body: $.edge: edge "D"-"C" was closed by an earlier event; it cannot be )"
            "closed again");
  EXPECT_EQ(message(R"({"type": "task_added", "edge": ["D", "C"], "task": {"priority": 1, )"
                    R"("risk": 1}})"),
            R"(request body: $.edge: edge "D"-"C" was closed by an earlier event; it cannot be )"
            "given a task");
  // Slowing first and closing later is the order things happen in: accepted.
  apply(R"({"type": "edge_slower", "edge": ["A", "D"], "factor": 2})");
  apply(R"({"type": "edge_closed", "edge": ["A", "D"]})");
  EXPECT_NO_THROW(resolve_state(mission, state));
}

TEST_F(Events, MalformedEventsNameTheProblem) {
  EXPECT_EQ(error_path(R"({"type": "teleport"})"), "$.type");
  EXPECT_EQ(error_path(R"({"kind": "position"})"), "$.type");
  EXPECT_EQ(error_path(R"({"type": "position", "at": "A", "edge": {"from": "A", "to": "B"}})"),
            "$");
  EXPECT_EQ(error_path(R"({"type": "edge_slower", "edge": ["A", "D"], "factor": -1})"), "$.factor");
  EXPECT_EQ(error_path(R"({"type": "task_changed", "task": "ab"})"), "$");
  EXPECT_EQ(error_path(R"({"type": "task_changed", "task": "ab", "risk": 0})"), "$.risk");
  EXPECT_EQ(error_path(R"({"type": "task_added", "edge": ["B", "D"], "task": {"priority": 1, )"
                       R"("risk": 101}})"),
            "$.task.risk");
  EXPECT_EQ(error_path(R"({"type": "task_done", "task": "nope"})"), "$.task");
  EXPECT_EQ(error_path(R"({"type": "edge_closed", "edge": ["A", "Q"]})"), "$.edge");
  EXPECT_EQ(error_path(R"({"type": "time", "time_available": 0})"), "$.time_available");
  EXPECT_EQ(error_path(R"({"type": "destination", "destination": "Q"})"), "$.destination");
  EXPECT_EQ(error_path(R"({"type": "position", "at": "Q"})"), "$.at");
  EXPECT_EQ(error_path(R"({"type": "position", "edge": {"from": "A", "to": "Q"}})"), "$.edge.to");
  EXPECT_EQ(error_path(R"({"type": "edge_closed", "edge": ["A", "B"], "why": "ice"})"), "$.why");
  EXPECT_TRUE(state.done.empty());  // a failed event leaves the state alone (applied to a copy)
}

}  // namespace
}  // namespace auvplan
