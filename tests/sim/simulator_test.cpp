#include "auvplan/sim/simulator.hpp"

#include <gtest/gtest.h>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/replan/replan.hpp"
#include "replan/fixtures.hpp"

namespace auvplan::sim {
namespace {

SimOptions repair_options() {
  SimOptions o;
  o.planner = "repair";
  o.plan_time_limit = 0.0;  // no clock: reproducible
  o.runs = 20;
  return o;
}

Route first_plan(const Mission& m) {
  ReplanOptions ro;
  ro.planner = "repair";
  return replan(m, MissionState{}, std::nullopt, StopCondition{}, ro).route;
}

TEST(SimEvent, Parses) {
  const SimEvent c = parse_sim_event("close:A-B@120");
  EXPECT_EQ(c.kind, SimEvent::Kind::Close);
  EXPECT_EQ(c.from, "A");
  EXPECT_EQ(c.to, "B");
  EXPECT_DOUBLE_EQ(c.time, 120.0);
  const SimEvent s = parse_sim_event("slow:1-17*1.5@0");
  EXPECT_EQ(s.kind, SimEvent::Kind::Slow);
  EXPECT_DOUBLE_EQ(s.factor, 1.5);
  EXPECT_EQ(s.to, "17");
  const SimEvent a = parse_sim_event("add:D-C:5:2:30@10.5");
  EXPECT_EQ(a.kind, SimEvent::Kind::Add);
  EXPECT_DOUBLE_EQ(a.task.priority, 5.0);
  EXPECT_DOUBLE_EQ(a.task.risk, 2.0);
  EXPECT_DOUBLE_EQ(a.task.duration, 30.0);
  for (const char* bad : {"close:A-B", "close:AB@1", "open:A-B@1", "slow:A-B@1", "slow:A-B*0@1",
                          "add:A-B:1@2", "close:A-B@x", "close:-B@1", "add:A-B:-1:2@0",
                          "add:A-B:1:0@0", "add:A-B:5e13:2@0", "add:A-B:1:1:-3@0"}) {
    EXPECT_THROW(parse_sim_event(bad), InputError) << bad;
  }
  try {
    parse_sim_event("add:A-B:-1:2@0");
  } catch (const InputError& e) {
    // Named by the event, not as "$.added[0].task.priority" of a state.
    EXPECT_EQ(std::string(e.what()),
              R"(--event: "add:A-B:-1:2@0": the task's priority: must be >= 0, got -1; expected )"
              "close:A-B@t, slow:A-B*factor@t or add:A-B:priority:risk[:duration]@t");
  }
  EXPECT_EQ(policy_from_string("events"), ReplanPolicy::Events);
  EXPECT_THROW(policy_from_string("always"), InputError);
}

TEST(Simulator, NoNoiseNoEventsFliesThePlanExactly) {
  const Mission m(testing::random_spec(5, 25, 0.5, 0.7, 9000));
  const Route plan = first_plan(m);
  const ValidationReport report = validate(m, plan);
  ASSERT_TRUE(report.ok());
  SimOptions o = repair_options();
  o.cv = 0.0;
  for (const auto policy : {ReplanPolicy::Never, ReplanPolicy::Events}) {
    const RunResult r = simulate_run(m, plan, o, policy, 0);
    EXPECT_TRUE(r.reached);
    EXPECT_TRUE(r.on_time);
    EXPECT_EQ(r.replans, 0);
    EXPECT_NEAR(r.weight, report.weight, 1e-9);
    EXPECT_NEAR(r.finish_time, report.travel_time, 1e-6);
    EXPECT_EQ(r.legs, static_cast<int>(plan.legs()));
  }
  // Re-planning at each waypoint with exact times never loses weight (the repair keeps the
  // rest of the plan when it still fits).
  const RunResult w = simulate_run(m, plan, o, ReplanPolicy::Waypoint, 0);
  EXPECT_TRUE(w.on_time);
  EXPECT_GE(w.weight, report.weight - 1e-9);
  EXPECT_EQ(w.replans, w.legs - 1);
}

TEST(Simulator, SameSeedSameResultsWhateverTheThreads) {
  const Mission m(testing::random_spec(8, 25, 0.5, 0.7, 7000));
  const Route plan = first_plan(m);
  SimOptions o = repair_options();
  o.cv = 0.3;
  o.threads = 1;
  const auto one = simulate(m, plan, o, ReplanPolicy::Waypoint);
  o.threads = 3;
  const auto three = simulate(m, plan, o, ReplanPolicy::Waypoint);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].weight, three[k].weight);
    EXPECT_EQ(one[k].finish_time, three[k].finish_time);
    EXPECT_EQ(one[k].replans, three[k].replans);
  }
  const Summary s = summarise(one);
  EXPECT_EQ(s.runs, 20);
  EXPECT_GT(s.weight_mean, 0.0);
  EXPECT_NE(to_csv(one).find("waypoint,0,"), std::string::npos);
}

TEST(Simulator, ClosedEdgeAheadForcesARePlanEvenWithoutPolicy) {
  const Mission m(testing::square_spec());
  const auto A = m.find("A"), B = m.find("B"), C = m.find("C");
  const Route plan{{A, B, C}, {}};
  SimOptions o = repair_options();
  o.cv = 0.0;
  o.events = {parse_sim_event("close:B-C@50")};
  const RunResult r = simulate_run(m, plan, o, ReplanPolicy::Never, 0);
  // At B (110 s) the edge B-C is closed; A is flown, so B has no way on: not reached.
  EXPECT_EQ(r.replans, 1);
  EXPECT_FALSE(r.reached);
  o.events = {parse_sim_event("close:A-B@0")};
  const RunResult q = simulate_run(m, plan, o, ReplanPolicy::Never, 0);
  EXPECT_EQ(q.replans, 1);
  EXPECT_TRUE(q.reached);
  EXPECT_NEAR(q.weight, 1.0, 1e-12);  // A-D-C or A-C: both weigh 1
  o.events = {parse_sim_event("close:X-B@0")};
  EXPECT_THROW(simulate(m, plan, o, ReplanPolicy::Never), InputError);
}

TEST(Simulator, AddedTaskIsCollectedWhenThePlanAdapts) {
  const Mission m(testing::square_spec());
  const auto A = m.find("A"), D = m.find("D"), C = m.find("C");
  const Route plan{{A, D, C}, {}};
  SimOptions o = repair_options();
  o.cv = 0.0;
  o.events = {parse_sim_event("add:D-C:50:1@0")};
  const RunResult r = simulate_run(m, plan, o, ReplanPolicy::Never, 0);
  EXPECT_NEAR(r.weight, 1.0 + 50.0, 1e-9);  // A-D (1) then the new D-C task (50)
  EXPECT_EQ(r.tasks, 2);
}

std::string event_error(const Mission& m, const std::vector<std::string>& texts) {
  std::vector<SimEvent> events;
  for (const auto& t : texts) events.push_back(parse_sim_event(t));
  try {
    check_events(m, events);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Simulator, EventsAreCheckedInTheirOrderAgainstTheMissionAsChanged) {
  const Mission m(testing::square_spec());  // B-D is no edge
  // A task added on B-D makes the edge; a later event may slow or close it.
  EXPECT_EQ(event_error(m, {"add:B-D:5:2@0", "close:B-D@0"}), "<no error>");
  EXPECT_EQ(event_error(m, {"add:B-D:5:2@0", "slow:D-B*2@10", "close:B-D@20"}), "<no error>");
  // The order is the runs' order, by time (ties as given), not the order of the flags.
  EXPECT_EQ(event_error(m, {"close:B-D@10", "add:B-D:5:2@0"}), "<no error>");
  EXPECT_EQ(event_error(m, {"add:B-D:5:2@10", "close:B-D@0"}),
            R"(--event close:B-D@0: no edge "B"-"D" in the mission)");
  EXPECT_EQ(event_error(m, {"close:B-D@0", "add:B-D:5:2@0"}),
            R"(--event close:B-D@0: no edge "B"-"D" in the mission)");
  // A closed edge is gone.
  EXPECT_EQ(event_error(m, {"close:A-B@0", "slow:A-B*2@5"}),
            R"(--event slow:A-B*2@5: edge "A"-"B" was closed by an earlier event; it cannot be )"
            "slowed");
  EXPECT_EQ(event_error(m, {"close:D-C@0", "add:C-D:5:2@1"}),
            R"(--event add:C-D:5:2@1: edge "C"-"D" was closed by an earlier event; it cannot be )"
            "given a task");
  EXPECT_EQ(event_error(m, {"close:D-C@0", "close:C-D@1"}),
            R"(--event close:C-D@1: edge "C"-"D" was closed by an earlier event; it cannot be )"
            "closed again");
  EXPECT_EQ(event_error(m, {"slow:A-B*2@0", "close:A-B@5"}), "<no error>");

  // The runs apply them the same way: the added-then-closed edge earns nothing.
  const Route plan{{m.find("A"), m.find("B"), m.find("C")}, {}};
  SimOptions o = repair_options();
  o.cv = 0.0;
  o.runs = 2;
  o.events = {parse_sim_event("add:B-D:500:1@0"), parse_sim_event("close:B-D@0")};
  for (const RunResult& r : simulate(m, plan, o, ReplanPolicy::Waypoint)) {
    EXPECT_TRUE(r.reached);
    EXPECT_LT(r.weight, 500.0);
  }
}

}  // namespace
}  // namespace auvplan::sim
