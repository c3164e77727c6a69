// Tour merging ("auto"): the union sub-mission and its widening by profitable edges, and the
// planner's contract: validated routes never worse than the optimum (brute force), a proof
// once the widened union is the whole mission, the ILS alone where merging does not apply,
// infeasible missions, parameters.
#include "auvplan/planners/merge/tour_merging_planner.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/merge/union_mission.hpp"
#include "auvplan/planners/registry.hpp"
#include "planners/search/search_fixtures.hpp"

namespace auvplan::merge {
namespace {

using search::testing::brute_force_weight;
using search::testing::random_mission;
using search::testing::RandomMissionOptions;

SolveResult solve_for(const Mission& m, double seconds, std::uint64_t seed,
                      const PlannerParams& params = {}) {
  StopCondition stop;
  stop.with_time_limit(seconds);
  SolveOptions o;
  o.seed = seed;
  return make_planner("auto", params)->solve(m, stop, o);
}

TEST(UnionMission, KeepsExactlyTheEdgesTheRoutesTravel) {
  const Mission m = random_mission(3, RandomMissionOptions{});  // 7 waypoints, complete
  const std::array<Route, 2> routes = {Route{{0, 2, 4, 6}, {}}, Route{{0, 4, 2, 1, 6}, {}}};
  const std::vector<EdgeIndex> kept = travelled_edges(m, routes);
  // 0-2, 2-4, 4-6 and 0-4, 2-1, 1-6 (4-2 is 2-4 again).
  EXPECT_EQ(kept.size(), 6U);
  const Mission sub = union_mission(m, routes);
  EXPECT_EQ(sub.size(), m.size());
  EXPECT_EQ(sub.edges().size(), 6U);
  EXPECT_TRUE(sub.has_edge(2, 1));
  EXPECT_FALSE(sub.has_edge(0, 6));
  EXPECT_FALSE(sub.has_edge(1, 4));
  for (const Route& r : routes) {
    const ValidationReport in_sub = validate(sub, r);
    const ValidationReport in_full = validate(m, r);
    EXPECT_DOUBLE_EQ(in_sub.weight, in_full.weight);
    EXPECT_DOUBLE_EQ(in_sub.travel_time, in_full.travel_time);
  }
}

TEST(UnionMission, ALegThatIsNotAnEdgeIsAnInternalError) {
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 100.0;
  for (const char* id : {"a", "b", "c"}) {
    WaypointSpec w;
    w.id = id;
    w.x = id[0] == 'a' ? 0.0 : (id[0] == 'b' ? 10.0 : 20.0);
    s.waypoints.push_back(w);
  }
  s.edges = {EdgeSpec{"a", "b", std::nullopt}, EdgeSpec{"b", "c", std::nullopt}};
  s.start = "a";
  s.destination = "c";
  const Mission m(std::move(s));
  const std::array<Route, 1> bad = {Route{{0, 2}, {}}};
  EXPECT_THROW(union_mission(m, bad), InternalError);
}

TEST(UnionMission, ExtraEdgesJoinTheUnion) {
  const Mission m = random_mission(3, RandomMissionOptions{});  // 7 waypoints, complete
  const std::array<Route, 1> routes = {Route{{0, 2, 4, 6}, {}}};
  const std::array<EdgeIndex, 2> extra = {m.edge_index(0, 6), m.edge_index(1, 5)};
  const Mission sub = union_mission(m, routes, extra);
  EXPECT_EQ(sub.edges().size(), 5U);  // 0-2, 2-4, 4-6, then 0-6 and 1-5
  EXPECT_TRUE(sub.has_edge(0, 6));
  EXPECT_TRUE(sub.has_edge(5, 1));
  EXPECT_FALSE(sub.has_edge(0, 4));
  const std::array<EdgeIndex, 1> beyond = {static_cast<EdgeIndex>(m.edges().size())};
  EXPECT_THROW(union_mission(m, routes, beyond), InternalError);
}

// Four waypoints, every pair joined, speed 1 and no task durations, so an edge's time is its
// length: A(0,0) B(10,0) C(0,10) D(30,0); weights (priority, risk 1) AB 1, AC 3, AD 6,
// BC 2, BD 2.5, CD 4.
Mission four_waypoints() {
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 100.0;
  const std::array<std::array<double, 2>, 4> at = {{{0, 0}, {10, 0}, {0, 10}, {30, 0}}};
  for (std::size_t i = 0; i < at.size(); ++i) {
    WaypointSpec w;
    w.id = std::string(1, static_cast<char>('A' + i));
    w.x = at[i][0];
    w.y = at[i][1];
    s.waypoints.push_back(w);
  }
  auto edge = [&](const char* a, const char* b, double priority) {
    TaskSpec t;
    t.id = std::string(a) + b;
    t.priority = priority;
    s.edges.push_back(EdgeSpec{a, b, t});
  };
  edge("A", "B", 1.0);
  edge("A", "C", 3.0);
  edge("A", "D", 6.0);
  edge("B", "C", 2.0);
  edge("B", "D", 2.5);
  edge("C", "D", 4.0);
  s.start = "A";
  s.destination = "D";
  return Mission(std::move(s));
}

TEST(ProfitableEdges, EachWaypointKeepsItsMostProfitableEdges) {
  const Mission m = four_waypoints();
  auto names = [&](const std::vector<EdgeIndex>& edges) {
    std::vector<std::string> out;
    for (const EdgeIndex e : edges) out.push_back(m.edge(e).task.id);
    std::sort(out.begin(), out.end());
    return out;
  };
  using Names = std::vector<std::string>;
  // Worth at 0.1 per second (weight - 0.1 x length): AB 0, AC 2, AD 3, BC 2 - 1.414 = 0.586,
  // BD 0.5, CD 4 - 3.162 = 0.838. Best of A: AD; of B: BC; of C: AC; of D: AD.
  EXPECT_EQ(names(profitable_edges(m, 1, 0.1)), (Names{"AC", "AD", "BC"}));
  // Two each: A AD AC, B BC BD, C AC CD, D AD CD: every edge but AB.
  EXPECT_EQ(names(profitable_edges(m, 2, 0.1)), (Names{"AC", "AD", "BC", "BD", "CD"}));
  // At rate 0 only weights count: A AD, B BD, C CD, D AD.
  EXPECT_EQ(names(profitable_edges(m, 1, 0.0)), (Names{"AD", "BD", "CD"}));
  EXPECT_EQ(profitable_edges(m, 3, 0.1).size(), 6U);
  EXPECT_TRUE(profitable_edges(m, 0, 0.1).empty());
}

TEST(TourMergingPlanner, WideningToTheWholeMissionProvesItsOptimum) {
  // Given time, each proven merge widens the union until it holds every edge of the
  // mission: then the proof is the mission's, and the result says so (unpriced merges:
  // priced ones prove the mission's optimum themselves, see below).
  RandomMissionOptions o;
  o.waypoints = 9;
  for (std::uint64_t k = 0; k < 3; ++k) {
    const Mission m = random_mission(7100 + k, o);
    const double best = brute_force_weight(m);
    if (best < 0.0) continue;
    const SolveResult r = solve_for(m, 1.0, k + 1, {{"price", "0"}});
    ASSERT_TRUE(r.found_feasible) << "mission " << k;
    EXPECT_EQ(r.status, SolveStatus::Optimal) << "mission " << k;
    const ValidationReport v = validate(m, r.route);
    ASSERT_TRUE(v.ok()) << v.summary();
    EXPECT_NEAR(v.weight, best, 1e-6) << "mission " << k;
    EXPECT_NEAR(r.bound, v.weight, 1e-9) << "mission " << k;
    // Without widening a merge proves only its union's optimum: no proof for the mission.
    EXPECT_EQ(solve_for(m, 0.2, k + 1, {{"widen", "0"}, {"price", "0"}}).status,
              SolveStatus::Feasible);
  }
}

TEST(TourMergingPlanner, NeverAboveAndUsuallyAtTheOptimum) {
  // 9-waypoint missions with edge profits: merging is on (time limit, cold, edge profits).
  RandomMissionOptions o;
  o.waypoints = 9;
  int missed = 0;
  for (std::uint64_t k = 0; k < 12; ++k) {
    const Mission m = random_mission(7000 + k, o);
    const double best = brute_force_weight(m);
    const SolveResult r = solve_for(m, 0.03, k + 1);
    if (best < 0.0) {
      EXPECT_FALSE(r.found_feasible) << "mission " << k;
      continue;
    }
    ASSERT_TRUE(r.found_feasible) << "mission " << k;
    EXPECT_TRUE(r.status == SolveStatus::Feasible || r.status == SolveStatus::Optimal);
    EXPECT_EQ(r.planner, "auto");
    const ValidationReport v = validate(m, r.route);
    ASSERT_TRUE(v.ok()) << "mission " << k << ": " << v.summary();
    EXPECT_LE(v.weight, best + 1e-6) << "mission " << k;
    // Optimal only with a proof: widened to the whole mission (see below).
    if (r.status == SolveStatus::Optimal) {
      EXPECT_NEAR(v.weight, best, 1e-6) << "mission " << k;
    }
    if (v.weight < best - 1e-6) ++missed;
  }
  EXPECT_LE(missed, 1);
}

// Mission kinds 0-4: a closed tour, a sparse graph (`density`), transit legs, directed times,
// waypoint profits only; `waypoints` each.
constexpr int kMissionKinds = 5;
RandomMissionOptions mission_kind(int kind, int waypoints, double density) {
  RandomMissionOptions o;
  o.waypoints = waypoints;
  o.tour = kind == 0;
  o.density = kind == 1 ? density : 1.0;
  o.allow_transit = kind == 2;
  o.directed = kind == 3;
  o.node_tasks = kind == 4;
  o.edge_tasks = kind != 4;
  return o;
}

TEST(TourMergingPlanner, ValidRoutesOnEveryKindOfMission) {
  // Forced on (merge=1): tours, sparse graphs, transit legs, directed times, node profits.
  for (int kind = 0; kind < kMissionKinds; ++kind) {
    const RandomMissionOptions o = mission_kind(kind, 12, 0.35);
    for (std::uint64_t k = 0; k < 4; ++k) {
      const Mission m = random_mission(100 * static_cast<std::uint64_t>(kind) + k, o);
      const SolveResult r = solve_for(m, 0.02, k + 1, {{"merge", "1"}});
      if (!r.found_feasible) continue;
      const ValidationReport v = validate(m, r.route);
      EXPECT_TRUE(v.ok()) << "kind " << kind << " mission " << k << ": " << v.summary();
      // The convergence never worsens and ends at the route's weight.
      ASSERT_FALSE(r.convergence.empty());
      for (std::size_t i = 1; i < r.convergence.size(); ++i) {
        EXPECT_LE(r.convergence[i], r.convergence[i - 1]);
      }
      EXPECT_LE(r.convergence.back(), -v.weight + 1e-6);
    }
  }
}

TEST(TourMergingPlanner, WidenedMergesOnEveryKindOfMissionProveOnlyTheOptimum) {
  // With time to widen (merge=1): every kind of mission, valid routes, and `optimal` only
  // at the exact planner's proven optimum.
  int proofs = 0;
  for (int kind = 0; kind < kMissionKinds; ++kind) {
    const RandomMissionOptions o = mission_kind(kind, 10, 0.4);
    for (std::uint64_t k = 0; k < 2; ++k) {
      const Mission m = random_mission(500 + 10 * static_cast<std::uint64_t>(kind) + k, o);
      const SolveResult r = solve_for(m, 0.5, k + 1, {{"merge", "1"}});
      if (!r.found_feasible) continue;
      const ValidationReport v = validate(m, r.route);
      ASSERT_TRUE(v.ok()) << "kind " << kind << " mission " << k << ": " << v.summary();
      if (r.status != SolveStatus::Optimal) continue;
      ++proofs;
      const SolveResult exact = make_planner("exact")->solve(m, StopCondition{}, SolveOptions{});
      ASSERT_EQ(exact.status, SolveStatus::Optimal);
      EXPECT_NEAR(v.weight, validate(m, exact.route).weight, 1e-6)
          << "kind " << kind << " mission " << k;
    }
  }
  EXPECT_GE(proofs, 5);  // most of them reach a merge of every edge in the time
}

// Runs `auto` with `params` on three missions of every kind (seeds from `first_seed`),
// each against brute force: valid routes, never above the optimum, `optimal` only at it
// (and then the bound too). Returns how many were proven.
int proofs_against_brute_force(std::uint64_t first_seed, const PlannerParams& params) {
  int proofs = 0;
  for (int kind = 0; kind < kMissionKinds; ++kind) {
    const RandomMissionOptions o = mission_kind(kind, 9, 0.5);
    for (std::uint64_t k = 0; k < 3; ++k) {
      const Mission m = random_mission(first_seed + 10 * static_cast<std::uint64_t>(kind) + k, o);
      const double best = brute_force_weight(m);
      if (best < 0.0) continue;
      const SolveResult r = solve_for(m, 1.0, k + 1, params);
      EXPECT_TRUE(r.found_feasible) << "kind " << kind << " mission " << k;
      if (!r.found_feasible) continue;
      const ValidationReport v = validate(m, r.route);
      EXPECT_TRUE(v.ok()) << "kind " << kind << " mission " << k << ": " << v.summary();
      EXPECT_LE(v.weight, best + 1e-6);
      if (r.status != SolveStatus::Optimal) continue;
      ++proofs;
      EXPECT_NEAR(v.weight, best, 1e-6) << "kind " << kind << " mission " << k;
      EXPECT_NEAR(r.bound, best, 1e-6) << "kind " << kind << " mission " << k;
    }
  }
  return proofs;
}

TEST(TourMergingPlanner, PricedMergesProveTheMissionsOptimumWithoutWidening) {
  // price=1: each merge is the exact planner on the whole mission from its union (the other
  // edges join by pricing), so even without widening an ended merge proves the mission's
  // optimum, on every kind of mission; the brute force agrees.
  EXPECT_GE(proofs_against_brute_force(900, {{"merge", "1"}, {"price", "1"}, {"widen", "0"}}), 8);
}

TEST(TourMergingPlanner, MergesPricedOnTheirUnionsStayValidAndProveOnlyTheWholeMission) {
  // price=2: each merge is the exact planner on the mission from its union, the edges its
  // root LP prices in joining the search and no others: valid routes, never above the
  // optimum, and `optimal` only when a widened union held every edge (then at the optimum).
  EXPECT_GE(proofs_against_brute_force(950, {{"merge", "1"}, {"price", "2"}}), 5);
}

TEST(TourMergingPlanner, TwoThreadsMergeInOneTreeOrInTwoChains) {
  // With two threads the merges' tree runs on both (`tree` 1, the default; the search on
  // the union beside each root loop, `root_search`, or not), or a second chain of merges
  // (from the widened union) runs beside the first (`tree` 0): valid routes,
  // never above the optimum, `optimal` only at it; on wall and on CPU clocks (a chain
  // counts its own thread's CPU time: one that read the other's clock would not stop while
  // that one waits; the tree's second worker reads the first's).
  RandomMissionOptions o;
  o.waypoints = 9;
  const std::vector<std::pair<std::string, PlannerParams>> variants = {
      {"one tree, the search beside its root loops", {{"shared_tree", "1"}}},
      {"one tree alone", {{"shared_tree", "1"}, {"root_search", "0"}}},
      {"two chains", {{"shared_tree", "0"}}}};
  for (const auto& [name, params] : variants) {
    SCOPED_TRACE(name);
    int proofs = 0;
    for (std::uint64_t k = 0; k < 6; ++k) {
      const Mission m = random_mission(7200 + k, o);
      const double best = brute_force_weight(m);
      if (best < 0.0) continue;
      for (const bool cpu : {false, true}) {
        StopCondition stop;
        stop.with_time_limit(k < 3 ? 0.03 : 0.5);
        if (cpu) stop.with_cpu_clock();
        SolveOptions so;
        so.seed = k + 1;
        so.threads = 2;
        const SolveResult r = make_planner("auto", params)->solve(m, stop, so);
        ASSERT_TRUE(r.found_feasible) << "mission " << k;
        const ValidationReport v = validate(m, r.route);
        ASSERT_TRUE(v.ok()) << "mission " << k << ": " << v.summary();
        EXPECT_LE(v.weight, best + 1e-6) << "mission " << k;
        if (r.status == SolveStatus::Optimal) {
          ++proofs;
          EXPECT_NEAR(v.weight, best, 1e-6) << "mission " << k;
        }
      }
    }
    EXPECT_GE(proofs, 3);  // the 0.5 s runs widen to the whole mission
  }
}

TEST(TourMergingPlanner, WithAnIterationLimitItIsTheSearchAlone) {
  // Deterministic runs (an iteration limit) are the ILS's: the same route as
  // make_iterated_local_search.
  RandomMissionOptions twelve;
  twelve.waypoints = 12;
  const Mission m = random_mission(11, twelve);
  StopCondition stop;
  stop.with_max_iterations(50);
  SolveOptions o;
  o.seed = 5;
  const SolveResult merged = make_planner("auto")->solve(m, stop, o);
  const SolveResult ils = make_iterated_local_search({})->solve(m, stop, o);
  EXPECT_EQ(merged.route, ils.route);
  EXPECT_EQ(merged.iterations, ils.iterations);
}

TEST(TourMergingPlanner, NoRouteFitsIsInfeasible) {
  RandomMissionOptions o;
  o.budget_share = 1e-6;
  const Mission m = random_mission(5, o);
  const SolveResult r = solve_for(m, 0.02, 1, {{"merge", "1"}});
  EXPECT_FALSE(r.found_feasible);
  EXPECT_EQ(r.status, SolveStatus::Infeasible);
}

// The merges' --verbose lines of one run (one thread), which say how each merge ran.
std::string merge_log(const Mission& m, const PlannerParams& params) {
  StopCondition stop;
  stop.with_time_limit(0.3);
  stop.with_cpu_clock();  // the starts and merges the same however loaded the machine
  SolveOptions o;
  o.verbose = true;
  testing::internal::CaptureStderr();
  make_planner("auto", params)->solve(m, stop, o);
  return testing::internal::GetCapturedStderr();
}

TEST(TourMergingPlanner, MergeWidenAndPriceKeysChangeHowTheMergesRun) {
  RandomMissionOptions o;
  o.waypoints = 12;
  const Mission m = random_mission(21, o);
  const std::string off = merge_log(m, {{"merge", "0"}});
  EXPECT_EQ(off.find("merged"), std::string::npos) << off;  // the ILS alone
  const std::string plain = merge_log(m, {{"merge", "1"}, {"price", "0"}, {"widen", "0"}});
  EXPECT_NE(plain.find("starts"), std::string::npos) << plain;
  EXPECT_NE(plain.find("; merged "), std::string::npos) << plain;
  EXPECT_EQ(plain.find("priced"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("widened"), std::string::npos) << plain;
  const std::string wide = merge_log(m, {{"merge", "1"}, {"first_widen", "3"}, {"widen", "0"}});
  EXPECT_NE(wide.find("widened by 3 edges a waypoint, merged"), std::string::npos) << wide;
  const std::string on_union = merge_log(m, {{"merge", "1"}, {"price", "2"}});
  EXPECT_NE(on_union.find(" edges, priced ("), std::string::npos) << on_union;
  const std::string on_mission = merge_log(m, {{"merge", "1"}, {"price", "1"}});
  EXPECT_NE(on_mission.find(", the rest priced"), std::string::npos) << on_mission;
}

TEST(TourMergingPlanner, ParametersOfBothLayersAreCheckedTogether) {
  // Both layers' keys in one set: the merge's reach the plan of the starts, the search's its
  // own struct.
  const TourMergingParams both =
      TourMergingParams::parse({{"starts", "6"}, {"pool", "4"}, {"merge", "0"}});
  EXPECT_EQ(plan_starts(1000, 10.0, both).count, 6);
  EXPECT_EQ(plan_starts(1000, 10.0, TourMergingParams{}).count, 4);
  EXPECT_EQ(both.search.pool, 4);
  EXPECT_EQ(both.merge, 0);
  EXPECT_THROW(make_planner("auto", {{"starts", "1"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"merge", "2"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"start_share", "1"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"start_share", "0.005"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"start_share", "-0.5"}}), InputError);
  // start_share -1 is automatic: 0.2 with the shared tree on two threads, else 0.3.
  const TourMergingParams automatic = TourMergingParams::parse({{"start_share", "-1"}});
  EXPECT_EQ(automatic.starts_share(2), 0.2);
  EXPECT_EQ(automatic.starts_share(1), 0.3);
  EXPECT_EQ(TourMergingParams::parse({{"start_share", "0.5"}}).starts_share(2), 0.5);
  EXPECT_THROW(make_planner("auto", {{"widen", "-1"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"side", "2"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"shared_tree", "-1"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"first_widen", "-2"}}), InputError);
  EXPECT_EQ(TourMergingParams::parse({{"shared_tree", "0"}}).starts_share(2), 0.3);
  EXPECT_THROW(make_planner("auto", {{"root_search", "2"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"price", "3"}}), InputError);
  EXPECT_THROW(make_planner("auto", {{"price", "-2"}}), InputError);
  try {
    make_planner("auto", {{"colour", "blue"}});
    FAIL() << "an unknown key was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    // The message lists the keys of both: the merge's and the search's.
    EXPECT_NE(what.find("starts"), std::string::npos) << what;
    EXPECT_NE(what.find("perturb"), std::string::npos) << what;
  }
}

TEST(PlanStarts, EachStartAsksForItsTimePerEdgeWithinTheShares) {
  // The automatic share on two threads (the merges' tree on both), 0.2: G1 (1197 edges) at
  // 0.1 s holds 4 starts of 4 us x 1197 = 4.79 ms in 20 ms, each given its 4.5 us x 1197 =
  // 5.39 ms (at least 5 ms, at most 12.5 ms); G2 (4886 edges) at 0.3 s holds 3 of 19.5 ms
  // in 60 ms, each given 21.99 ms. On one thread, or with tree=0, it is 0.3 (below).
  const TourMergingParams defaults;
  const StartPlan g1_default = plan_starts(1197, 0.1, defaults, 0, 2);
  EXPECT_EQ(g1_default.count, 4);
  EXPECT_NEAR(g1_default.slice, 4.5e-6 * 1197, 1e-12);
  const StartPlan g2_default = plan_starts(4886, 0.3, defaults, 0, 2);
  EXPECT_EQ(g2_default.count, 3);
  EXPECT_NEAR(g2_default.slice, 4.5e-6 * 4886, 1e-12);
  EXPECT_EQ(plan_starts(4886, 0.3, defaults, 0, 1).count, 4);
  TourMergingParams chains;
  chains.shared_tree = false;
  EXPECT_EQ(plan_starts(4886, 0.3, chains, 0, 2).count, 4);

  TourMergingParams p;  // 4 starts, start_share 0.3
  p.start_share = 0.3;
  // G1 (1197 edges) at 0.1 s: 4.5 us x 1197 = 5.39 ms, below the least share: 7.5 ms.
  StartPlan g1 = plan_starts(1197, 0.1, p);
  EXPECT_EQ(g1.count, 4);
  EXPECT_NEAR(g1.slice, 7.5e-3, 1e-12);
  // G2 (4886 edges) at 0.3 s: 21.99 ms, below 22.5 ms.
  StartPlan g2 = plan_starts(4886, 0.3, p);
  EXPECT_EQ(g2.count, 4);
  EXPECT_NEAR(g2.slice, 22.5e-3, 1e-12);
  // At 1 s likewise: 0.3 s / 4.
  EXPECT_NEAR(plan_starts(4886, 1.0, p).slice, 0.075, 1e-12);
  // Twice G2's edges at 0.3 s: 0.09 s holds two starts of 4 us x 9772 = 39 ms, each of at
  // least 45 ms (their 4.5 us x 9772 = 43.97 ms is less).
  StartPlan big = plan_starts(9772, 0.3, p);
  EXPECT_EQ(big.count, 2);
  EXPECT_NEAR(big.slice, 45e-3, 1e-12);
  // G2 at 0.1 s: 30 ms holds one start of 19.5 ms: no merge; merge=1 forces two, each
  // given its 4.5 us x 4886 = 21.987 ms (within 15 ms and half of 0.1 s / 2).
  EXPECT_EQ(plan_starts(4886, 0.1, p).count, 1);
  StartPlan forced = plan_starts(4886, 0.1, p, 2);
  EXPECT_EQ(forced.count, 2);
  EXPECT_NEAR(forced.slice, 21.987e-3, 1e-12);
  // At 0.04 s: two forced starts of 6 ms at least, 10 ms at most: 10 ms.
  EXPECT_NEAR(plan_starts(4886, 0.04, p, 2).slice, 0.01, 1e-12);
  EXPECT_EQ(plan_starts(4886, 0.001, p).count, 0);
}

}  // namespace
}  // namespace auvplan::merge
