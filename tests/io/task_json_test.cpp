// One task reader for every document that holds a task: the same task text is accepted or
// refused identically in a mission (an edge's task), a re-planning state ("added") and a
// "task_added" event, with the same problem at the same key.

#include "auvplan/io/task_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

// What reading one task gave: the task, or the error's path below the task and its problem.
struct Outcome {
  std::optional<TaskSpec> task;
  std::string suffix;   // the error's JSON path after the task's own path
  std::string problem;  // the error's text after "source: path: "
};

template <class Read>
Outcome outcome(const std::string& source, const std::string& task_path, Read&& read) {
  try {
    return {read(), "", ""};
  } catch (const InputError& e) {
    EXPECT_EQ(e.path().rfind(task_path, 0), 0u) << e.what();
    const std::string prefix = source + ": " + e.path() + ": ";
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    return {std::nullopt, e.path().substr(task_path.size()), what.substr(prefix.size())};
  }
}

Outcome from_mission(const json& task) {
  json doc = {{"format", "auvplan-mission/1"},
              {"vehicle", {{"speed", 1}}},
              {"time_available", 100},
              {"start", "a"},
              {"destination", "b"},
              {"waypoints", {{{"id", "a"}, {"x", 0}, {"y", 0}}, {{"id", "b"}, {"x", 3}, {"y", 4}}}},
              {"edges", {{{"from", "a"}, {"to", "b"}, {"task", task}}}}};
  return outcome("m.json", "$.edges[0].task",
                 [&] { return *mission_spec_from_text(doc.dump(), "m.json").edges[0].task; });
}

Outcome from_state(const json& task) {
  const json doc = {{"format", "auvplan-state/1"},
                    {"added", {{{"edge", {"a", "b"}}, {"task", task}}}}};
  return outcome("s.json", "$.added[0].task",
                 [&] { return state_from_json(doc, "s.json").added[0].task; });
}

Outcome from_event(const json& task) {
  const json doc = {{"type", "task_added"}, {"edge", {"a", "b"}}, {"task", task}};
  return outcome("e.json", "$.task", [&] { return event_from_json(doc, "e.json").added->task; });
}

void expect_same(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.task.has_value(), b.task.has_value()) << a.problem << " | " << b.problem;
  if (a.task) {
    EXPECT_EQ(a.task->id, b.task->id);
    EXPECT_EQ(a.task->priority, b.task->priority);
    EXPECT_EQ(a.task->risk, b.task->risk);
    EXPECT_EQ(a.task->duration, b.task->duration);
  } else {
    EXPECT_EQ(a.suffix, b.suffix);
    EXPECT_EQ(a.problem, b.problem);
  }
}

TEST(TaskJson, TheSameTaskTextReadsTheSameInEveryDocument) {
  const char* texts[] = {
      R"({"priority": 3, "risk": 2})",
      R"({"id": "t1", "priority": 3, "risk": 2, "duration": 40})",
      R"({"id": 7, "priority": 3, "risk": 2})",
      R"({"priority": 3, "risk": 2, "name": "survey the wreck"})",  // informative, accepted
      R"({"priority": 3, "risk": 2, "name": 5})",                   // but a string
      R"({"priority": 3})",                                         // risk is required
      R"({"priority": "high", "risk": 2})",
      R"({"priority": 3, "risk": 2, "colour": "red"})",
      R"({"priority": 3, "risk": 2, "durration": 1})",
      R"({"id": "", "priority": 3, "risk": 2})",
      R"({"id": 1.5, "priority": 3, "risk": 2})",
      R"([3, 2])",
  };
  for (const char* text : texts) {
    SCOPED_TRACE(text);
    const json task = json::parse(text);
    const Outcome m = from_mission(task);
    expect_same(m, from_state(task));
    expect_same(m, from_event(task));
  }
}

TEST(TaskJson, ReadsEveryKeyAndRefusesWhatTheFormatDoesNot) {
  const Outcome named = from_event(json::parse(R"({"id": 7, "priority": 3, "risk": 2,
                                                   "duration": 40, "name": "wreck"})"));
  ASSERT_TRUE(named.task);
  EXPECT_EQ(named.task->id, "7");
  EXPECT_EQ(named.task->priority, 3.0);
  EXPECT_EQ(named.task->risk, 2.0);
  EXPECT_EQ(named.task->duration, 40.0);

  const Outcome bad_name = from_state(json::parse(R"({"priority": 3, "risk": 2, "name": 5})"));
  EXPECT_EQ(bad_name.suffix, ".name");
  EXPECT_EQ(bad_name.problem, "expected a string, got number");

  const Outcome misspelt =
      from_mission(json::parse(R"({"priority": 3, "risk": 2, "durration": 1})"));
  EXPECT_EQ(misspelt.suffix, ".durration");
  EXPECT_NE(misspelt.problem.find("did you mean \"duration\""), std::string::npos);

  const Outcome missing = from_event(json::parse(R"({"priority": 3})"));
  EXPECT_EQ(missing.suffix, ".risk");
  EXPECT_EQ(missing.problem, "missing required key");
}

TEST(TaskJson, WritesWhatItReads) {
  const TaskSpec t{"t1", 3.0, 2.0, 40.0};
  const json doc = task_to_json(t);
  const JsonObject o(doc, "w", "$");
  const TaskSpec back = task_from_json(o);
  EXPECT_EQ(back.id, "t1");
  EXPECT_EQ(back.priority, 3.0);
  EXPECT_EQ(back.risk, 2.0);
  EXPECT_EQ(back.duration, 40.0);
  EXPECT_FALSE(task_to_json(TaskSpec{"", 1.0, 1.0, 0.0}).contains("id"));
}

}  // namespace
}  // namespace auvplan
