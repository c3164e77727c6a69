// Mission(parent, MissionEdit), the derived constructor re-planning builds its missions
// with, must be exactly Mission(edited spec).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <string>

#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"
#include "fixtures.hpp"

namespace auvplan {
namespace {

// The edit applied to a copy of the parent's spec, the slow way.
MissionSpec edited_spec(const Mission& parent, const MissionEdit& edit) {
  MissionSpec s = parent.spec();
  if (edit.name) s.name = *edit.name;
  if (edit.start) s.start = parent.waypoint(*edit.start).id;
  if (edit.destination) s.destination = parent.waypoint(*edit.destination).id;
  if (edit.time_available) s.time_available = *edit.time_available;
  if (edit.transit_time_matrix) s.transit_time_matrix = edit.transit_time_matrix;
  for (const auto& [k, t] : edit.edge_tasks) s.edges[static_cast<std::size_t>(k)].task = t;
  for (const auto& [i, t] : edit.waypoint_tasks) s.waypoints[static_cast<std::size_t>(i)].task = t;
  std::vector<EdgeSpec> kept;
  for (std::size_t k = 0; k < s.edges.size(); ++k) {
    if (edit.removed_edges.empty() || !edit.removed_edges[k]) kept.push_back(s.edges[k]);
  }
  s.edges = kept;
  return s;
}

bool same_task(const std::optional<TaskSpec>& a, const std::optional<TaskSpec>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->id == b->id && a->priority == b->priority && a->risk == b->risk &&
                a->duration == b->duration);
}

bool same_value(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Every observable part of two missions, the first difference as text ("" when equal).
std::string difference(const Mission& a, const Mission& b) {
  const auto& sa = a.spec();
  const auto& sb = b.spec();
  if (sa.name != sb.name || sa.start != sb.start || sa.destination != sb.destination ||
      sa.time_available != sb.time_available || sa.speed != sb.speed || sa.source != sb.source ||
      sa.allow_transit != sb.allow_transit)
    return "spec header";
  if (sa.transit_time_matrix.has_value() != sb.transit_time_matrix.has_value())
    return "spec transit matrix";
  if (sa.transit_time_matrix) {
    for (std::size_t q = 0; q < sa.transit_time_matrix->size(); ++q) {
      if (!same_value((*sa.transit_time_matrix)[q], (*sb.transit_time_matrix)[q]))
        return "spec transit matrix entry";
    }
  }
  if (sa.waypoints.size() != sb.waypoints.size()) return "waypoint count";
  for (std::size_t i = 0; i < sa.waypoints.size(); ++i) {
    if (sa.waypoints[i].id != sb.waypoints[i].id || sa.waypoints[i].x != sb.waypoints[i].x ||
        !same_task(sa.waypoints[i].task, sb.waypoints[i].task))
      return "spec waypoint " + std::to_string(i);
  }
  if (sa.edges.size() != sb.edges.size()) return "spec edge count";
  for (std::size_t k = 0; k < sa.edges.size(); ++k) {
    if (sa.edges[k].from != sb.edges[k].from || sa.edges[k].to != sb.edges[k].to ||
        !same_task(sa.edges[k].task, sb.edges[k].task))
      return "spec edge " + std::to_string(k);
  }
  if (a.start() != b.start() || a.destination() != b.destination()) return "ends";
  if (a.has_node_profits() != b.has_node_profits() || a.has_edge_tasks() != b.has_edge_tasks())
    return "profit flags";
  if (a.edges().size() != b.edges().size()) return "edge count";
  for (std::size_t k = 0; k < a.edges().size(); ++k) {
    const Edge& x = a.edges()[k];
    const Edge& y = b.edges()[k];
    if (x.a != y.a || x.b != y.b || x.distance != y.distance || x.has_task != y.has_task ||
        x.weight != y.weight || (x.has_task && !same_task(x.task, y.task)))
      return "edge " + std::to_string(k);
  }
  const auto n = static_cast<NodeIndex>(a.size());
  for (NodeIndex i = 0; i < n; ++i) {
    if (a.find(a.waypoint(i).id) != i || b.find(a.waypoint(i).id) != i) return "find";
    if (a.node_weight(i) != b.node_weight(i) || a.node_time(i) != b.node_time(i))
      return "node profit " + std::to_string(i);
    const auto na = a.neighbours(i);
    const auto nb = b.neighbours(i);
    if (!std::equal(na.begin(), na.end(), nb.begin(), nb.end()))
      return "neighbours " + std::to_string(i);
    for (NodeIndex j = 0; j < n; ++j) {
      if (a.edge_index(i, j) != b.edge_index(i, j)) return "edge index";
      if (!same_value(a.leg_time(i, j), b.leg_time(i, j))) return "leg time";
      if (!same_value(a.transit_time(i, j), b.transit_time(i, j))) return "transit time";
      if (a.edge_weight(i, j) != b.edge_weight(i, j)) return "edge weight";
    }
  }
  return "";
}

std::string input_error_path(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.path();
  }
  return "(no error)";
}

RC_GTEST_PROP(MissionEdit, SameAsTheEditedSpec, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1000000);
  const int n = *rc::gen::inRange(3, 20);
  MissionSpec spec = testing::random_spec(seed, n, 0.6, 0.7, 9000);
  Rng rng(seed + 7);
  if (rng.chance(0.3)) {
    for (auto& w : spec.waypoints) {
      if (rng.chance(0.3)) w.task = TaskSpec{"", 2.0, 4.0, 5.0};
    }
  }
  const Mission parent(spec);
  MissionEdit edit;
  if (rng.chance(0.5)) edit.name = "edited";
  if (rng.chance(0.5)) edit.start = static_cast<NodeIndex>(rng.below(parent.size()));
  if (rng.chance(0.5)) edit.destination = static_cast<NodeIndex>(rng.below(parent.size()));
  if (rng.chance(0.5)) edit.time_available = rng.uniform(1.0, 20000.0);
  if (rng.chance(0.5)) {
    std::vector<double> t = parent.transit_time_matrix().data();
    for (auto& x : t) {
      if (std::isfinite(x) && rng.chance(0.2)) x *= rng.uniform(0.5, 2.0);
      if (std::isfinite(x) && rng.chance(0.05)) x = kInfinity;
    }
    edit.transit_time_matrix = std::move(t);
  }
  int fresh = 0;
  for (std::size_t k = 0; k < parent.edges().size(); ++k) {
    if (rng.chance(0.1)) edit.edge_tasks.emplace_back(static_cast<EdgeIndex>(k), std::nullopt);
    if (rng.chance(0.1)) {
      TaskSpec t{rng.chance(0.5) ? "" : "new" + std::to_string(fresh++), rng.uniform(0.0, 9.0),
                 rng.uniform(1.0, 100.0), rng.uniform(0.0, 50.0)};
      if (parent.edge(static_cast<EdgeIndex>(k)).has_task && rng.chance(0.5))
        t.id = parent.edge(static_cast<EdgeIndex>(k)).task.id;  // a changed task keeps its id
      edit.edge_tasks.emplace_back(static_cast<EdgeIndex>(k), t);
    }
  }
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(parent.size()); ++i) {
    if (rng.chance(0.1)) edit.waypoint_tasks.emplace_back(i, std::nullopt);
    if (rng.chance(0.1)) edit.waypoint_tasks.emplace_back(i, TaskSpec{"", 1.0, 2.0, 3.0});
  }
  if (rng.chance(0.7)) {
    edit.removed_edges.assign(parent.edges().size(), 0);
    for (auto& r : edit.removed_edges) r = rng.chance(0.3) ? 1 : 0;
    edit.removed_edges[rng.below(parent.edges().size())] = 0;  // at least one edge stays
  }
  const Mission slow(edited_spec(parent, edit));
  const Mission fast(parent, edit);
  RC_ASSERT(difference(slow, fast) == "");
  // And derived again from the derived one (re-planning: updated, then residual).
  MissionEdit again;
  again.time_available = 100.0;
  again.removed_edges.assign(fast.edges().size(), 0);
  again.removed_edges.back() = fast.edges().size() > 1 ? 1 : 0;
  RC_ASSERT(difference(Mission(edited_spec(fast, again)), Mission(fast, again)) == "");
}

TEST(MissionEdit, InvalidEditsAreTheSameInputErrors) {
  const Mission parent(testing::square_spec());
  auto both = [&](const MissionEdit& edit) {
    const std::string slow = input_error_path([&] { Mission m(edited_spec(parent, edit)); });
    const std::string fast = input_error_path([&] { Mission m(parent, edit); });
    EXPECT_EQ(slow, fast);
    return fast;
  };
  MissionEdit bad_time;
  bad_time.time_available = -1.0;
  EXPECT_EQ(both(bad_time), "$.time_available");
  MissionEdit bad_task;
  bad_task.edge_tasks.emplace_back(1, TaskSpec{"bc", -1.0, 3.0, 20.0});
  EXPECT_EQ(both(bad_task), "$.edges[1].task.priority");
  MissionEdit bad_risk;
  bad_risk.waypoint_tasks.emplace_back(2, TaskSpec{"", 1.0, 0.0, 0.0});
  EXPECT_EQ(both(bad_risk), "$.waypoints[2].task.risk");
  MissionEdit duplicate;
  duplicate.edge_tasks.emplace_back(3, TaskSpec{"ab", 1.0, 1.0, 0.0});  // D-C gets A-B's id
  EXPECT_EQ(both(duplicate), "$.edges[3].task.id");
  MissionEdit nan_time;
  nan_time.transit_time_matrix = parent.transit_time_matrix().data();
  (*nan_time.transit_time_matrix)[1] = std::nan("");  // A->B
  EXPECT_EQ(both(nan_time), "$.edges[0]");
  MissionEdit no_edges;
  no_edges.removed_edges.assign(parent.edges().size(), 1);
  EXPECT_EQ(both(no_edges), "$.edges");
  MissionEdit wrong_size;
  wrong_size.removed_edges.assign(2, 0);
  EXPECT_THROW(Mission(parent, wrong_size), InternalError);
}

TEST(MissionEdit, RemovedEdgesShiftTheIndicesAndKeepTheOrder) {
  const Mission parent(testing::square_spec());
  MissionEdit edit;
  edit.removed_edges = {1, 0, 0, 1, 0};  // A-B and D-C go
  const Mission m(parent, edit);
  ASSERT_EQ(m.edges().size(), 3u);
  EXPECT_EQ(m.spec().edges[0].from, "B");
  EXPECT_EQ(m.edge_index(m.find("A"), m.find("C")), 2);
  EXPECT_FALSE(m.has_edge(m.find("A"), m.find("B")));
  EXPECT_EQ(m.neighbours(m.find("A")).size(), 2u);
}

}  // namespace
}  // namespace auvplan
