// LegTable::reachable() against enumeration: a waypoint it rules out is on no route that
// fits, and one on a fitting route is never ruled out.
#include "planners/search/leg_table.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "planners/search/search_fixtures.hpp"

namespace auvplan::search {
namespace {

using testing::random_mission;
using testing::RandomMissionOptions;

/// Per waypoint: some simple route through it fits the time (any choice of transit legs).
std::vector<char> on_some_fitting_route(const Mission& m) {
  const auto n = static_cast<NodeIndex>(m.size());
  std::vector<char> used(m.size(), 0);
  std::vector<NodeIndex> path{m.start()};
  std::vector<char> seen(m.size(), 0);
  seen[static_cast<std::size_t>(m.start())] = 1;
  // The quickest time of the path so far: every leg in its quicker mode, node times once.
  std::function<void(double)> dfs = [&](double time) {
    const NodeIndex u = path.back();
    for (NodeIndex v = 0; v < n; ++v) {
      if (!m.has_edge(u, v)) continue;
      double leg = m.leg_time(u, v);
      if (m.allow_transit()) leg = std::min(leg, m.transit_time(u, v));
      if (!(leg < kInfinity)) continue;
      const bool closing = v == m.destination() && m.closed_tour();
      const double t = time + leg + (closing ? 0.0 : m.node_time(v));
      if (t > m.time_available()) continue;
      if (v == m.destination()) {
        if (!m.closed_tour() || path.size() >= 3) {
          for (const NodeIndex w : path) used[static_cast<std::size_t>(w)] = 1;
          used[static_cast<std::size_t>(v)] = 1;
        }
        continue;
      }
      if (seen[static_cast<std::size_t>(v)] != 0) continue;
      seen[static_cast<std::size_t>(v)] = 1;
      path.push_back(v);
      dfs(t);
      path.pop_back();
      seen[static_cast<std::size_t>(v)] = 0;
    }
  };
  dfs(m.node_time(m.start()));
  return used;
}

TEST(LegTable, ReachableNeverRulesOutAWaypointOfAFittingRoute) {
  int ruled_out = 0;
  for (int variant = 0; variant < 16; ++variant) {
    RandomMissionOptions o;
    o.waypoints = 8;
    o.density = 0.5;
    o.budget_share = 0.12;
    o.tour = (variant & 1) != 0;
    o.allow_transit = (variant & 2) != 0;
    o.directed = (variant & 4) != 0;
    o.node_tasks = (variant & 8) != 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const Mission m = random_mission(seed * 97 + static_cast<std::uint64_t>(variant), o);
      const LegTable t(m);
      const std::vector<char> used = on_some_fitting_route(m);
      for (NodeIndex k = 0; k < static_cast<NodeIndex>(m.size()); ++k) {
        if (k == m.start() || k == m.destination()) {
          EXPECT_TRUE(t.reachable(k));
          continue;
        }
        if (used[static_cast<std::size_t>(k)] != 0) {
          EXPECT_TRUE(t.reachable(k)) << "variant " << variant << " seed " << seed << " k " << k;
        }
        if (!t.reachable(k)) ++ruled_out;
      }
    }
  }
  // The budgets are tight enough that the bound has something to rule out.
  EXPECT_GT(ruled_out, 50);
}

TEST(LegTable, ReachableByHand) {
  // s - a - d in a line 100 m apart at 1 m/s, and b 400 m beyond d, joined to a and d: the
  // quickest route through b is s -> a -> b -> d, 100 + 500 + 400 = 1000 s (s -> d -> b
  // would leave the destination). c has no edge at all.
  MissionSpec s;
  s.source = "hand";
  s.name = "line";
  s.speed = 1.0;
  for (const auto& [id, x] : std::vector<std::pair<std::string, double>>{
           {"s", 0}, {"a", 100}, {"d", 200}, {"b", 600}, {"c", 50}}) {
    WaypointSpec w;
    w.id = id;
    w.x = x;
    s.waypoints.push_back(w);
  }
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"s", "a"}, {"a", "d"}, {"d", "b"}, {"a", "b"}, {"s", "d"}}) {
    EdgeSpec e;
    e.from = from;
    e.to = to;
    s.edges.push_back(e);
  }
  s.start = "s";
  s.destination = "d";
  for (const double budget : {999.0, 1000.0}) {
    s.time_available = budget;
    const Mission m(s);
    const LegTable t(m);
    EXPECT_TRUE(t.reachable(m.find("s")));
    EXPECT_TRUE(t.reachable(m.find("a")));
    EXPECT_TRUE(t.reachable(m.find("d")));
    EXPECT_EQ(t.reachable(m.find("b")), budget >= 1000.0);
    EXPECT_FALSE(t.reachable(m.find("c")));
  }
}

}  // namespace
}  // namespace auvplan::search
