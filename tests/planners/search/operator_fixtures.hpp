#pragma once
// Random routes for the operators' tests, and the full re-evaluation their deltas are
// checked against: auvplan::evaluate on the route as a Route, which knows nothing of the
// search's prefix sums, leg table or deltas.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/model/rng.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/moves.hpp"
#include "planners/search/neighbours.hpp"
#include "planners/search/search_fixtures.hpp"
#include "planners/search/search_route.hpp"
#include "planners/search/search_state.hpp"

namespace auvplan::search::testing {

inline constexpr double kDeltaTol = 1e-6;

/// A random simple route start..destination through up to `interior` random waypoints.
inline std::vector<NodeIndex> random_route(const Mission& m, Rng& rng, int interior) {
  std::vector<NodeIndex> middle;
  for (NodeIndex v = 0; v < static_cast<NodeIndex>(m.size()); ++v) {
    if (v != m.start() && v != m.destination()) middle.push_back(v);
  }
  rng.shuffle(std::span<NodeIndex>(middle));
  middle.resize(static_cast<std::size_t>(std::min<int>(interior, static_cast<int>(middle.size()))));
  std::vector<NodeIndex> nodes{m.start()};
  nodes.insert(nodes.end(), middle.begin(), middle.end());
  nodes.push_back(m.destination());
  return nodes;
}

/// Transit on a random half of the legs that have the choice.
inline std::vector<std::uint8_t> random_modes(const LegTable& t,
                                              const std::vector<NodeIndex>& nodes, Rng& rng) {
  std::vector<std::uint8_t> modes(nodes.size() - 1, kTask);
  for (std::size_t p = 0; p + 1 < nodes.size(); ++p) {
    modes[p] = t.has_choice(nodes[p], nodes[p + 1]) && rng.chance(0.5) ? kTransit : kTask;
  }
  return modes;
}

/// The route's travel time and weight computed from scratch by the evaluator.
inline RouteMetrics full_evaluation(const Mission& m, const SearchRoute& r) {
  return evaluate(m, r.to_route());
}

/// The change from `before` to `after`, measured by the evaluator, equals the delta; and
/// the route's own running totals agree with the evaluator.
inline void expect_delta_is_measured_change(const Mission& m, const SearchRoute& before,
                                            const SearchRoute& after, const Delta& d,
                                            const std::string& what) {
  const RouteMetrics b = full_evaluation(m, before);
  const RouteMetrics a = full_evaluation(m, after);
  EXPECT_NEAR(a.travel_time - b.travel_time, d.dt, kDeltaTol) << what;
  EXPECT_NEAR(a.weight - b.weight, d.dw, kDeltaTol) << what;
  EXPECT_NEAR(after.time(), a.travel_time, kDeltaTol) << what;
  EXPECT_NEAR(after.weight(), a.weight, kDeltaTol) << what;
}

/// The route's running totals equal the evaluator's (an operator without a delta).
inline void expect_totals_are_evaluated(const Mission& m, const SearchRoute& r,
                                        const std::string& what) {
  const RouteMetrics e = full_evaluation(m, r);
  EXPECT_NEAR(r.time(), e.travel_time, kDeltaTol) << what;
  EXPECT_NEAR(r.weight(), e.weight, kDeltaTol) << what;
}

/// One random mission of a variant (bits: closed tour, transit allowed, directed times,
/// waypoint tasks), its leg table, full candidate lists and a random route.
struct OperatorCase {
  Mission mission;
  LegTable table;
  NeighbourLists all;
  SearchRoute route;
  std::string name;

  OperatorCase(int variant, std::uint64_t seed, int interior, double budget_share = 2.0)
      : mission(make_mission(variant, seed, budget_share)),
        table(mission),
        all(mission, 0),
        name("variant " + std::to_string(variant) + " seed " + std::to_string(seed)) {
    Rng rng(seed);
    const auto nodes = random_route(mission, rng, interior);
    route.assign(table, nodes, random_modes(table, nodes, rng));
  }

  /// A search state over this case (no exchange rate: lexicographic reordering).
  SearchState state(LocalSearchParams params = {}) const { return {table, all, all, params}; }

  static Mission make_mission(int variant, std::uint64_t seed, double budget_share) {
    RandomMissionOptions o;
    o.waypoints = 12;
    o.tour = (variant & 1) != 0;
    o.allow_transit = (variant & 2) != 0;
    o.directed = (variant & 4) != 0;
    o.node_tasks = (variant & 8) != 0;
    o.budget_share = budget_share;
    return random_mission(seed * 31 + static_cast<std::uint64_t>(variant), o);
  }
};

/// Calls f on every variant (0..15) and seeds 1..seeds.
inline void for_each_case(int seeds, int interior, const std::function<void(OperatorCase&)>& f,
                          double budget_share = 2.0) {
  for (int variant = 0; variant < 16; ++variant) {
    for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
      OperatorCase c(variant, seed, interior, budget_share);
      f(c);
    }
  }
}

/// improve_at (no exchange rate: lexicographic) leaves the route as it was or improves it,
/// with consistent totals; over all cases it finds something.
template <typename Op>
void expect_improve_at_improves(const LocalSearchParams& params) {
  int applied = 0;
  for_each_case(5, 7, [&](OperatorCase& c) {
    SearchState s = c.state(params);
    s.rate = 0.0;
    for (int p = 0; p <= c.route.legs(); ++p) {
      SearchRoute r = c.route;
      if (!Op::improve_at(s, r, p)) {
        EXPECT_EQ(r.nodes(), c.route.nodes()) << c.name;
        continue;
      }
      ++applied;
      EXPECT_LE(r.time(), c.table.budget()) << c.name;
      EXPECT_TRUE(
          r.weight() > c.route.weight() + kWeightEps ||
          (r.weight() >= c.route.weight() - kWeightEps && r.time() < c.route.time() - kTimeEps))
          << c.name << " p " << p;
      expect_totals_are_evaluated(c.mission, r, c.name);
    }
  });
  EXPECT_GT(applied, 0);
}

/// improve_at from every position: a move is applied exactly when one of the operator's
/// moves from there improves, and it improves (more weight, or as much in less time).
template <typename Op>
void expect_improve_at_applies_only_improvements(bool run_moves) {
  int applied = 0;
  for_each_case(6, 7, [&](OperatorCase& c) {
    LocalSearchParams params;
    params.run_moves = run_moves;
    SearchState s = c.state(params);
    for (int p = 0; p <= c.route.legs(); ++p) {
      SearchRoute r = c.route;
      const double slack = c.table.budget() - r.time();
      bool any = false;
      for (int q = run_moves ? p - 1 : p; q <= p; ++q) {
        const Delta d = Op::evaluate(c.table, r, q, slack);
        any = any || (q >= 1 && q < r.legs() && (run_moves ? q + 2 <= r.legs() : true) &&
                      improves(d, slack));
      }
      const bool moved = Op::improve_at(s, r, p);
      EXPECT_EQ(moved, any) << c.name << " p " << p;
      if (!moved) continue;
      ++applied;
      EXPECT_TRUE(r.weight() > c.route.weight() + kWeightEps ||
                  (r.weight() >= c.route.weight() - kWeightEps && r.time() < c.route.time()))
          << c.name;
      expect_totals_are_evaluated(c.mission, r, c.name);
    }
  });
  EXPECT_GT(applied, 0);
}

}  // namespace auvplan::search::testing
