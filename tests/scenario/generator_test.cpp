#include "auvplan/scenario/generator.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>
#include <vector>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan {
namespace {

// Breadth-first search over the spec's edges, by waypoint id.
bool connected(const MissionSpec& spec) {
  const std::size_t n = spec.waypoints.size();
  std::vector<std::vector<std::size_t>> adj(n);
  for (const auto& e : spec.edges) {
    const auto a = static_cast<std::size_t>(std::stoul(e.from) - 1);
    const auto b = static_cast<std::size_t>(std::stoul(e.to) - 1);
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  std::vector<bool> seen(n, false);
  std::vector<std::size_t> stack{0};
  seen[0] = true;
  std::size_t count = 1;
  while (!stack.empty()) {
    const std::size_t u = stack.back();
    stack.pop_back();
    for (std::size_t v : adj[u]) {
      if (!seen[v]) {
        seen[v] = true;
        ++count;
        stack.push_back(v);
      }
    }
  }
  return count == n;
}

std::string dump(const MissionSpec& spec) { return mission_spec_to_json(spec).dump(1); }

TEST(Generator, PresetsHaveThePapersSizes) {
  const MissionSpec g1 = generate_scenario(scenario_preset("G1"));
  EXPECT_EQ(g1.waypoints.size(), 50U);
  EXPECT_EQ(g1.edges.size(), 1197U);
  EXPECT_EQ(g1.time_available, 25200.0);
  EXPECT_EQ(g1.speed, 3.0);
  EXPECT_EQ(g1.start, "1");
  EXPECT_EQ(g1.destination, "50");

  const MissionSpec g2 = generate_scenario(scenario_preset("G2"));
  EXPECT_EQ(g2.waypoints.size(), 100U);
  EXPECT_EQ(g2.edges.size(), 4886U);
  EXPECT_EQ(g2.destination, "100");

  const ScenarioSpec mc = scenario_preset("montecarlo");
  EXPECT_EQ(mc.topology, Topology::Gaussian);
  const MissionSpec m = generate_scenario(mc);
  EXPECT_EQ(m.waypoints.size(), 20U);
  EXPECT_EQ(m.edges.size(), 186U);
  EXPECT_EQ(m.time_available, 30600.0);
  EXPECT_EQ(m.destination, "20");
}

TEST(Generator, UnknownPresetIsAnInputError) {
  EXPECT_THROW(scenario_preset("G3"), InputError);
  EXPECT_THROW(scenario_preset("g1"), InputError);
}

TEST(Generator, IdsAreIntegersOneToN) {
  const MissionSpec spec = generate_scenario(scenario_preset("montecarlo"));
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    EXPECT_EQ(spec.waypoints[i].id, std::to_string(i + 1));
    EXPECT_TRUE(spec.waypoints[i].numeric_id);
  }
  const auto doc = mission_spec_to_json(spec);
  EXPECT_TRUE(doc["start"].is_number_integer());
  EXPECT_EQ(doc["destination"].get<int>(), 20);
  EXPECT_TRUE(doc["edges"][0]["from"].is_number_integer());
}

TEST(Generator, SameSeedSameBytesOtherSeedOtherMission) {
  ScenarioSpec s = scenario_preset("G1");
  s.seed = 42;
  const std::string a = dump(generate_scenario(s));
  const std::string b = dump(generate_scenario(s));
  EXPECT_EQ(a, b);
  s.seed = 43;
  EXPECT_NE(a, dump(generate_scenario(s)));
}

TEST(Generator, RoundTripsThroughTheMissionFormat) {
  ScenarioSpec s = scenario_preset("montecarlo");
  s.seed = 9;
  const MissionSpec spec = generate_scenario(s);
  const MissionSpec back = mission_spec_from_json(mission_spec_to_json(spec), "roundtrip");
  EXPECT_EQ(dump(spec), dump(back));
  const Mission mission(back);
  EXPECT_EQ(mission.size(), 20U);
}

TEST(Generator, EdgesAreSortedUniquePairsWithoutSelfLoops) {
  ScenarioSpec s;
  s.waypoints = 30;
  s.edges = 200;
  s.seed = 3;
  const MissionSpec spec = generate_scenario(s);
  std::set<std::pair<int, int>> pairs;
  std::pair<int, int> previous{0, 0};
  for (const auto& e : spec.edges) {
    const std::pair<int, int> p{std::stoi(e.from), std::stoi(e.to)};
    EXPECT_LT(p.first, p.second);
    EXPECT_LT(previous, p);
    previous = p;
    pairs.insert(p);
  }
  EXPECT_EQ(pairs.size(), 200U);
  EXPECT_TRUE(connected(spec));
}

TEST(Generator, DistributionsStayInTheirRanges) {
  const MissionSpec spec = generate_scenario(scenario_preset("G2"));
  std::set<double> priorities;
  double priority_sum = 0.0;
  double risk_sum = 0.0;
  double duration_sum = 0.0;
  std::set<std::string> task_ids;
  for (const auto& e : spec.edges) {
    ASSERT_TRUE(e.task.has_value());
    const TaskSpec& t = *e.task;
    EXPECT_EQ(t.priority, std::floor(t.priority));
    EXPECT_GE(t.priority, 1.0);
    EXPECT_LE(t.priority, 10.0);
    EXPECT_GE(t.risk, 1.0);
    EXPECT_LE(t.risk, 5.0);
    EXPECT_EQ(t.risk, std::round(t.risk * 100.0) / 100.0);  // the double nearest 2 decimals
    EXPECT_EQ(t.duration, std::floor(t.duration));
    EXPECT_GE(t.duration, 60.0);
    EXPECT_LE(t.duration, 300.0);
    EXPECT_EQ(t.id, "survey-" + e.from + "-" + e.to);
    task_ids.insert(t.id);
    priorities.insert(t.priority);
    priority_sum += t.priority;
    risk_sum += t.risk;
    duration_sum += t.duration;
  }
  EXPECT_EQ(task_ids.size(), spec.edges.size());
  EXPECT_EQ(priorities.size(), 10U);  // every value 1..10 drawn among 4886 edges
  const auto n = static_cast<double>(spec.edges.size());
  // Uniform means 5.5, 3.0 and 180 s; 4886 draws put them within a few standard errors.
  EXPECT_NEAR(priority_sum / n, 5.5, 0.15);
  EXPECT_NEAR(risk_sum / n, 3.0, 0.06);
  EXPECT_NEAR(duration_sum / n, 180.0, 4.0);
  for (const auto& w : spec.waypoints) {
    EXPECT_GE(w.x, 0.0);
    EXPECT_LE(w.x, 10000.0);
    EXPECT_GE(w.y, 0.0);
    EXPECT_LE(w.y, 10000.0);
    EXPECT_GE(w.z, 0.0);
    EXPECT_LE(w.z, 100.0);
    EXPECT_EQ(w.x, std::round(w.x * 10.0) / 10.0);
    EXPECT_EQ(w.z, std::round(w.z * 10.0) / 10.0);
    EXPECT_FALSE(w.task.has_value());
  }
}

TEST(Generator, GaussianTopologyClustersAroundTheCentreInsideTheBox) {
  ScenarioSpec s = scenario_preset("montecarlo");
  s.waypoints = 2000;
  s.edges = 1999;
  const MissionSpec spec = generate_scenario(s);
  double sx = 0.0, sxx = 0.0, sz = 0.0;
  for (const auto& w : spec.waypoints) {
    EXPECT_GE(w.x, 0.0);
    EXPECT_LE(w.x, 10000.0);
    EXPECT_GE(w.z, 0.0);
    EXPECT_LE(w.z, 100.0);
    sx += w.x;
    sxx += w.x * w.x;
    sz += w.z;
  }
  const double n = 2000.0;
  const double mean = sx / n;
  const double sd = std::sqrt(sxx / n - mean * mean);
  EXPECT_NEAR(mean, 5000.0, 150.0);
  EXPECT_NEAR(sz / n, 50.0, 1.5);
  // sigma = 2500 m truncated at +-2 sigma: sd = 0.88 * 2500 = 2200 m (a uniform box: 2887).
  EXPECT_NEAR(sd, 2200.0, 120.0);
}

TEST(Generator, EdgeCountDoesNotMoveTheWaypoints) {
  ScenarioSpec s = scenario_preset("G1");
  const MissionSpec dense = generate_scenario(s);
  s.edges = 49;
  const MissionSpec tree = generate_scenario(s);
  ASSERT_EQ(tree.edges.size(), 49U);
  EXPECT_TRUE(connected(tree));
  for (std::size_t i = 0; i < dense.waypoints.size(); ++i) {
    EXPECT_EQ(dense.waypoints[i].x, tree.waypoints[i].x);
    EXPECT_EQ(dense.waypoints[i].z, tree.waypoints[i].z);
  }
}

TEST(Generator, CompleteGraphByDefault) {
  ScenarioSpec s;
  s.waypoints = 12;
  const MissionSpec spec = generate_scenario(s);
  EXPECT_EQ(spec.edges.size(), 66U);
}

TEST(Generator, OptionsClosedTourTransitAndNodeTasks) {
  ScenarioSpec s;
  s.waypoints = 15;
  s.edges = 40;
  s.closed_tour = true;
  s.allow_transit = true;
  s.placement = TaskPlacement::Waypoints;
  const MissionSpec spec = generate_scenario(s);
  EXPECT_EQ(spec.start, "1");
  EXPECT_EQ(spec.destination, "1");
  EXPECT_TRUE(spec.allow_transit);
  for (const auto& e : spec.edges) EXPECT_FALSE(e.task.has_value());
  int with_task = 0;
  for (const auto& w : spec.waypoints) {
    if (w.id == "1") {
      EXPECT_FALSE(w.task.has_value());
      continue;
    }
    ASSERT_TRUE(w.task.has_value());
    EXPECT_EQ(w.task->id, "task-" + w.id);
    ++with_task;
  }
  EXPECT_EQ(with_task, 14);
  const Mission mission(spec);
  EXPECT_TRUE(mission.closed_tour());
  EXPECT_TRUE(mission.has_node_profits());
  EXPECT_FALSE(mission.has_edge_tasks());

  s.closed_tour = false;
  const MissionSpec path = generate_scenario(s);
  EXPECT_FALSE(path.waypoints.back().task.has_value());  // the destination has none
  EXPECT_TRUE(path.waypoints[1].task.has_value());
}

TEST(Generator, RejectsSpecsItCannotGenerate) {
  auto expect_bad = [](ScenarioSpec s, const std::string& option) {
    try {
      generate_scenario(s);
      ADD_FAILURE() << "accepted a bad " << option;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), option) << e.what();
    }
  };
  ScenarioSpec s;
  s.waypoints = 10;
  s.edges = 46;  // 45 pairs
  expect_bad(s, "--edges");
  s.edges = 8;  // fewer than n - 1: cannot be connected
  expect_bad(s, "--edges");
  s.edges = -1;
  s.waypoints = 1;
  expect_bad(s, "--waypoints");
  s.waypoints = 2;
  s.closed_tour = true;
  expect_bad(s, "--waypoints");
  s.closed_tour = false;
  s.waypoints = kMaxScenarioWaypoints + 1;
  expect_bad(s, "--waypoints");
  s = ScenarioSpec{};
  s.time_available = 0.0;
  expect_bad(s, "--time-available");
  s = ScenarioSpec{};
  s.speed = std::nan("");
  expect_bad(s, "--speed");
  s = ScenarioSpec{};
  s.tasks.priority_min = 5;
  s.tasks.priority_max = 4;
  expect_bad(s, "--priority");
  s = ScenarioSpec{};
  s.tasks.risk_min = 0.0;
  expect_bad(s, "--risk");
  s = ScenarioSpec{};
  s.tasks.risk_max = 101.0;
  expect_bad(s, "--risk");
  s = ScenarioSpec{};
  s.tasks.duration_min = -1;
  expect_bad(s, "--duration");
  s = ScenarioSpec{};
  s.gaussian_sigma = 0.0;
  expect_bad(s, "--sigma");
  s.gaussian_sigma = 1e308;  // positions are redrawn until inside the box: never, at this width
  expect_bad(s, "--sigma");
}

TEST(Generator, ExtremesTreeAndCompleteAreConnected) {
  for (std::int64_t n : {2, 3, 7, 64}) {
    ScenarioSpec s;
    s.waypoints = n;
    s.edges = n - 1;
    const MissionSpec tree = generate_scenario(s);
    EXPECT_EQ(tree.edges.size(), static_cast<std::size_t>(n - 1));
    EXPECT_TRUE(connected(tree)) << n;
    s.edges = n * (n - 1) / 2;
    EXPECT_EQ(generate_scenario(s).edges.size(), static_cast<std::size_t>(n * (n - 1) / 2));
  }
}

TEST(Generator, DemoMissionIsFixedAndValid) {
  const MissionSpec a = generate_scenario(demo_scenario());
  EXPECT_EQ(dump(a), dump(generate_scenario(demo_scenario())));
  const Mission mission(a);
  EXPECT_EQ(mission.size(), 50U);
  EXPECT_EQ(mission.edges().size(), 1197U);
}

RC_GTEST_PROP(GeneratorProperty, ExactEdgeCountConnectedAndValid,
              (std::uint64_t seed, std::uint8_t n_raw, std::uint32_t m_raw, bool gaussian)) {
  const std::int64_t n = 2 + n_raw % 39;
  const std::int64_t pairs = n * (n - 1) / 2;
  const std::int64_t m = (n - 1) + static_cast<std::int64_t>(m_raw % (pairs - (n - 1) + 1));
  ScenarioSpec s;
  s.waypoints = n;
  s.edges = m;
  s.seed = seed;
  s.topology = gaussian ? Topology::Gaussian : Topology::Uniform;
  const MissionSpec spec = generate_scenario(s);
  RC_ASSERT(static_cast<std::int64_t>(spec.edges.size()) == m);
  RC_ASSERT(connected(spec));
  const Mission mission(spec);  // the validating constructor accepts it
  RC_ASSERT(static_cast<std::int64_t>(mission.edges().size()) == m);
  RC_ASSERT(dump(spec) == dump(generate_scenario(s)));
}

}  // namespace
}  // namespace auvplan
