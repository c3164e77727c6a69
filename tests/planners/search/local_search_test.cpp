// The local search's kept insertion bests (add() remembers every free waypoint's best
// insertion from one call to the next) must choose exactly what a fresh scan chooses,
// whatever happened to the route in between.
#include "planners/search/local_search.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "auvplan/model/rng.hpp"
#include "planners/search/moves.hpp"
#include "planners/search/search_fixtures.hpp"

namespace auvplan::search {
namespace {

using testing::random_mission;
using testing::RandomMissionOptions;

/// A random simple route start..destination through `interior` random waypoints.
std::vector<NodeIndex> random_nodes(const Mission& m, Rng& rng, int interior) {
  std::vector<NodeIndex> middle;
  for (NodeIndex v = 0; v < static_cast<NodeIndex>(m.size()); ++v) {
    if (v != m.start() && v != m.destination()) middle.push_back(v);
  }
  rng.shuffle(std::span<NodeIndex>(middle));
  middle.resize(static_cast<std::size_t>(interior));
  std::vector<NodeIndex> nodes{m.start()};
  nodes.insert(nodes.end(), middle.begin(), middle.end());
  nodes.push_back(m.destination());
  return nodes;
}

/// Applies one random change to r: a removal, a 2-opt reversal, or a whole new route.
void change(const LegTable& t, const Mission& m, SearchRoute& r, Rng& rng) {
  const auto kind = rng.below(3);
  if (kind == 0 && r.legs() >= 3) {
    const int p = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs() - 1)));
    if (removable(t, r, p)) r.remove(p, kTask);
  } else if (kind == 1 && r.legs() >= 4) {
    const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs() - 3)));
    const int j = i + 2 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs() - i - 3)));
    r.reverse(i, j, kTask, kTask);
  } else {
    const auto nodes = random_nodes(m, rng, 2 + static_cast<int>(rng.below(4)));
    r.assign(t, nodes, {});
  }
}

TEST(LocalSearch, KeptInsertionBestsChooseWhatAFreshScanChooses) {
  for (const bool tour : {false, true}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      RandomMissionOptions o;
      o.waypoints = 14;
      o.tour = tour;
      o.node_tasks = seed % 2 == 0;
      o.directed = seed % 3 == 0;
      o.budget_share = 0.6;
      const Mission m = random_mission(seed * 7 + (tour ? 1000 : 0), o);
      const LegTable t(m);
      const NeighbourLists all(m, 0);
      LocalSearch kept(t, all, all, LocalSearchParams{});
      Rng rng(seed);
      SearchRoute r;
      r.assign(t, random_nodes(m, rng, 2), {});
      int inserted = 0;
      for (int step = 0; step < 40; ++step) {
        change(t, m, r, rng);
        if (!kept.repair(r)) continue;
        SearchRoute fresh_route = r;
        LocalSearch fresh(t, all, all, LocalSearchParams{});
        kept.add(r);
        fresh.add(fresh_route);
        ASSERT_EQ(r.nodes(), fresh_route.nodes()) << "mission " << seed << " step " << step;
        EXPECT_LE(r.time(), t.budget());
        inserted += r.legs();
      }
      EXPECT_GT(inserted, 0);
    }
  }
}

}  // namespace
}  // namespace auvplan::search
