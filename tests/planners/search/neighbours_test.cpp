// Candidate lists: the nearest legs, and the most profitable legs (weight minus a rate
// times time) that the auto planner's reordering moves use on edge-profit missions.
#include "planners/search/neighbours.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "planners/search/leg_table.hpp"
#include "planners/search/search_fixtures.hpp"

namespace auvplan::search {
namespace {

using testing::random_mission;
using testing::RandomMissionOptions;

std::vector<NodeIndex> list_of(const NeighbourLists& lists, NodeIndex i) {
  const auto l = lists.of(i);
  return {l.begin(), l.end()};
}

/// w0 in the corner; w1 near but worth little, w2 farther and worth much, w3 farthest and
/// worth half as much (speed 1 m/s, no task durations: a leg's time is its length).
Mission corner_mission() {
  MissionSpec s;
  s.source = "test";
  s.name = "corner";
  s.speed = 1.0;
  const double xy[4][2] = {{0, 0}, {100, 0}, {0, 300}, {500, 0}};
  for (int i = 0; i < 4; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = xy[i][0];
    w.y = xy[i][1];
    s.waypoints.push_back(w);
  }
  const double priority[4] = {0, 1, 10, 5};
  const double risk[4] = {0, 5, 1, 1};
  for (int b = 1; b < 4; ++b) {
    EdgeSpec e;
    e.from = "w0";
    e.to = fmt::format("w{}", b);
    TaskSpec t;
    t.id = fmt::format("t{}", b);
    t.priority = priority[b];
    t.risk = risk[b];
    t.duration = 0.0;
    e.task = t;
    s.edges.push_back(e);
  }
  s.start = "w0";
  s.destination = "w3";
  s.time_available = 10000.0;
  return Mission(std::move(s));
}

TEST(NeighbourLists, MostProfitableLegsByHand) {
  const Mission m = corner_mission();
  const LegTable t(m);
  // Nearest: w1 (100 s), w2 (300 s), w3 (500 s).
  EXPECT_EQ(list_of(NeighbourLists(m, 3), 0), (std::vector<NodeIndex>{1, 2, 3}));
  // Rate 0.01 per s: w1 0.2 - 1 = -0.8, w2 10 - 3 = 7, w3 5 - 5 = 0.
  EXPECT_EQ(list_of(NeighbourLists(m, t, 3, 0.01), 0), (std::vector<NodeIndex>{2, 3, 1}));
  EXPECT_EQ(list_of(NeighbourLists(m, t, 2, 0.01), 0), (std::vector<NodeIndex>{2, 3}));
  // Rate 0: weight alone; rate 1: time dominates, as the nearest lists.
  EXPECT_EQ(list_of(NeighbourLists(m, t, 3, 0.0), 0), (std::vector<NodeIndex>{2, 3, 1}));
  EXPECT_EQ(list_of(NeighbourLists(m, t, 3, 1.0), 0), (std::vector<NodeIndex>{1, 2, 3}));
  // w1 has one leg only.
  EXPECT_EQ(list_of(NeighbourLists(m, t, 3, 0.01), 1), (std::vector<NodeIndex>{0}));
}

TEST(NeighbourLists, MostProfitableLegsAgreeWithARankingFromTheMission) {
  // Ranked independently from the Mission's own matrices: best mode of the leg, far end's
  // task, the two directions averaged.
  for (int variant = 0; variant < 8; ++variant) {
    RandomMissionOptions o;
    o.waypoints = 12;
    o.density = 0.6;
    o.allow_transit = (variant & 1) != 0;
    o.directed = (variant & 2) != 0;
    o.node_tasks = (variant & 4) != 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const Mission m = random_mission(seed * 31 + static_cast<std::uint64_t>(variant), o);
      const LegTable t(m);
      const double rate = 0.02;
      auto value = [&](NodeIndex a, NodeIndex b) {
        double v = m.edge_weight(a, b) - rate * m.leg_time(a, b);
        if (m.allow_transit()) v = std::max(v, -rate * m.transit_time(a, b));
        return v + m.node_weight(b) - rate * m.node_time(b);
      };
      const NeighbourLists lists(m, t, 4, rate);
      EXPECT_FALSE(lists.full());
      // Ranked among the 6 nearest only (as on large graphs).
      const NeighbourLists nearest(m, 6);
      const NeighbourLists among(m, t, 4, rate, &nearest);
      for (NodeIndex u = 0; u < static_cast<NodeIndex>(m.size()); ++u) {
        for (const bool all : {true, false}) {
          std::vector<std::pair<double, NodeIndex>> ranked;
          for (const NodeIndex v : all ? m.neighbours(u) : nearest.of(u)) {
            ranked.emplace_back(-0.5 * (value(u, v) + value(v, u)), v);
          }
          std::sort(ranked.begin(), ranked.end());
          const std::vector<NodeIndex> got = list_of(all ? lists : among, u);
          ASSERT_EQ(got.size(), std::min<std::size_t>(4, ranked.size()));
          for (std::size_t q = 0; q < got.size(); ++q) {
            EXPECT_EQ(got[q], ranked[q].second)
                << "variant " << variant << " seed " << seed << (all ? "" : " among");
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace auvplan::search
