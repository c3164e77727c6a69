// Every move's O(1) delta must equal the change measured after applying it.
#include "planners/search/moves.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "planners/search/leg_table.hpp"
#include "planners/search/operator_fixtures.hpp"
#include "planners/search/search_fixtures.hpp"
#include "planners/search/search_route.hpp"

namespace auvplan::search {
namespace {

using testing::random_mission;
using testing::random_modes;
using testing::random_route;
using testing::RandomMissionOptions;

constexpr double kTol = 1e-6;

void expect_delta(const SearchRoute& before, const SearchRoute& after, const Delta& d,
                  const char* move) {
  EXPECT_NEAR(after.time() - before.time(), d.dt, kTol) << move;
  EXPECT_NEAR(after.weight() - before.weight(), d.dw, kTol) << move;
}

class MovesTest : public ::testing::TestWithParam<int> {};

TEST_P(MovesTest, DeltasEqualRecomputedChanges) {
  const int variant = GetParam();
  RandomMissionOptions o;
  o.waypoints = 12;
  o.tour = (variant & 1) != 0;
  o.allow_transit = (variant & 2) != 0;
  o.directed = (variant & 4) != 0;
  o.node_tasks = (variant & 8) != 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    const Mission m = random_mission(seed * 31 + static_cast<std::uint64_t>(variant), o);
    const LegTable t(m);
    Rng rng(seed);
    const auto nodes = random_route(m, rng, 7);
    const auto modes = random_modes(t, nodes, rng);
    SearchRoute r;
    r.assign(t, nodes, modes);
    const int legs = r.legs();
    ASSERT_GE(legs, 4);

    for (int p = 0; p < legs; ++p) {
      for (NodeIndex k = 0; k < static_cast<NodeIndex>(m.size()); ++k) {
        if (r.visited(k)) continue;
        const Delta d = insert_delta(t, r, k, p, kInfinity);
        ASSERT_TRUE(d.ok);
        SearchRoute after = r;
        after.insert(p, k, d.modes[0], d.modes[1]);
        expect_delta(r, after, d, "insert");
        for (int q = 1; q < legs; ++q) {
          const Delta e = replace_delta(t, r, q, k, kInfinity);
          SearchRoute replaced = r;
          replaced.remove(q, kTask);
          replaced.insert(q - 1, k, e.modes[0], e.modes[1]);
          expect_delta(r, replaced, e, "replace");
        }
      }
    }
    for (int p = 1; p < legs; ++p) {
      const Delta d = remove_delta(t, r, p, kInfinity);
      ASSERT_TRUE(d.ok);
      SearchRoute after = r;
      after.remove(p, d.modes[0]);
      expect_delta(r, after, d, "remove");
    }
    for (int i = 0; i < legs; ++i) {
      for (int j = i + 2; j < legs; ++j) {
        const Delta d = two_opt_delta(t, r, i, j, kInfinity);
        if (!d.ok) continue;
        SearchRoute after = r;
        after.reverse(i, j, d.modes[0], d.modes[1]);
        expect_delta(r, after, d, "2-opt");
        EXPECT_EQ(after.node(i + 1), r.node(j));
      }
    }
    for (int i = 1; i < legs; ++i) {
      for (int e = i; e < std::min(legs, i + 3); ++e) {
        for (int p = 0; p < legs; ++p) {
          if (p >= i - 1 && p <= e) continue;
          for (const bool reversed : {false, true}) {
            const Delta d = or_opt_delta(t, r, i, e, p, reversed, kInfinity);
            if (!d.ok) continue;
            SearchRoute after = r;
            after.move_segment(i, e, p, reversed, d.modes.data());
            expect_delta(r, after, d, "or-opt");
            EXPECT_EQ(after.legs(), legs);
          }
        }
      }
    }
    for (int p = 1; p < legs; ++p) {
      for (int q = p + 1; q < legs; ++q) {
        const Delta d = swap_delta(t, r, p, q, kInfinity);
        ASSERT_TRUE(d.ok);
        SearchRoute after = r;
        after.swap(p, q, d.modes.data());
        expect_delta(r, after, d, "swap");
        EXPECT_EQ(after.node(p), r.node(q));
      }
    }
    // Runs: 0..2 nodes at p.. give way to 0..2 unvisited ones (the first two free nodes).
    std::vector<NodeIndex> unvisited;
    for (NodeIndex k = 0; k < static_cast<NodeIndex>(m.size()); ++k) {
      if (!r.visited(k)) unvisited.push_back(k);
    }
    ASSERT_GE(unvisited.size(), 2U);
    for (int p = 1; p <= legs; ++p) {
      for (int len = 0; len <= 2; ++len) {
        for (int count = 0; count <= 2; ++count) {
          if (len == 0 && count == 0) continue;
          const Delta d = run_delta(t, r, p, len, unvisited.data(), count, kInfinity);
          if (!run_replaceable(t, r, p, len, count)) {
            EXPECT_FALSE(d.ok);
            continue;
          }
          ASSERT_TRUE(d.ok);
          SearchRoute after = r;
          after.replace_run(p, len, {unvisited.data(), static_cast<std::size_t>(count)},
                            d.modes.data());
          expect_delta(r, after, d, "run");
          ASSERT_EQ(after.legs(), legs - len + count);
          for (int c = 0; c < count; ++c) EXPECT_EQ(after.position(unvisited[c]), p + c);
          for (int q = p; q < p + len; ++q) EXPECT_FALSE(after.visited(r.node(q)));
          if (len == 1 && count == 1) {
            const Delta e = replace_delta(t, r, p, unvisited[0], kInfinity);
            EXPECT_NEAR(e.dt, d.dt, kTol);
            EXPECT_NEAR(e.dw, d.dw, kTol);
          }
        }
      }
    }
    for (int p = 0; p < legs; ++p) {
      const Delta d = toggle_delta(t, r, p);
      if (!d.ok) continue;
      EXPECT_TRUE(o.allow_transit);
      SearchRoute after = r;
      after.set_mode(p, d.modes[0]);
      expect_delta(r, after, d, "toggle");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, MovesTest, ::testing::Range(0, 16));

TEST(SearchRoute, PrefixSumsMatchHandComputedTimes) {
  // Three waypoints on a line, 100 m apart, speed 1 m/s; one task of 30 s on w0-w1.
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 1000.0;
  for (int i = 0; i < 3; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = 100.0 * i;
    s.waypoints.push_back(w);
  }
  TaskSpec task;
  task.priority = 6.0;
  task.risk = 2.0;
  task.duration = 30.0;
  s.edges = {{"w0", "w1", task}, {"w1", "w2", std::nullopt}, {"w0", "w2", std::nullopt}};
  s.start = "w0";
  s.destination = "w2";
  const Mission m(std::move(s));
  const LegTable t(m);
  SearchRoute r;
  const std::vector<NodeIndex> nodes{0, 1, 2};
  r.assign(t, nodes, {});
  EXPECT_DOUBLE_EQ(r.time(), 230.0);
  EXPECT_DOUBLE_EQ(r.weight(), 3.0);
  EXPECT_DOUBLE_EQ(r.forward_time(0, 2), 230.0);
  EXPECT_DOUBLE_EQ(r.reverse_time(0, 2), 230.0);
  const Delta d = remove_delta(t, r, 1, kInfinity);
  EXPECT_DOUBLE_EQ(d.dt, 200.0 - 230.0);
  EXPECT_DOUBLE_EQ(d.dw, -3.0);
}

}  // namespace
}  // namespace auvplan::search
