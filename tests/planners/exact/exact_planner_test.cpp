#include "auvplan/planners/exact/exact_planner.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/profitable_edges.hpp"
#include "auvplan/planners/merge/union_mission.hpp"
#include "auvplan/planners/registry.hpp"
#include "planners/exact/instances.hpp"

namespace auvplan {
namespace {

using test_exact::BruteForce;
using test_exact::RandomKind;

SolveResult solve_exact(const Mission& m, StopCondition stop = StopCondition{},
                        const PlannerParams& params = {}, const SolveOptions& options = {}) {
  auto planner = make_planner("exact", params);
  return planner->solve(m, stop, options);
}

// The exact planner's own API, as tour merging calls it.
SolveResult solve_exact(const Mission& m, const PlannerParams& params, const SolveOptions& options,
                        const ExactRequest& request) {
  ExactPlanner planner(parse_exact_params(params));
  return planner.solve(m, StopCondition{}, options, request);
}

// A tour of OPLib berlin52-gen4-60 (optimum 2089) collecting 2085.
Route berlin52_route_of_2085(const Mission& m) {
  Route warm;
  for (const int id :
       {1,  22, 18, 3, 17, 21, 30, 23, 20, 50, 16, 44, 34, 35, 36, 39, 40, 37, 38, 48,
        24, 5,  15, 6, 4,  25, 26, 27, 28, 12, 43, 10, 8,  41, 19, 45, 32, 49, 1}) {
    warm.nodes.push_back(m.find(std::to_string(id)));
  }
  return warm;
}

// Compares the exact planner with brute force on `count` random missions of one kind.
void check_against_brute_force(const RandomKind& kind, std::uint64_t first_seed, int count,
                               const PlannerParams& params = {}, const SolveOptions& options = {},
                               const ExactRequest& request = {}) {
  int feasible = 0;
  for (int k = 0; k < count; ++k) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
    const Mission m(test_exact::random_spec(kind, seed));
    const double optimum = BruteForce(m).solve();
    const SolveResult r = solve_exact(m, params, options, request);
    SCOPED_TRACE(fmt::format("seed {} n {} closed {} transit {} asymmetric {} nodes {}", seed,
                             kind.n, kind.closed, kind.allow_transit, kind.asymmetric,
                             kind.node_tasks));
    if (optimum == -kInfinity) {
      EXPECT_EQ(r.status, SolveStatus::Infeasible);
      EXPECT_FALSE(r.found_feasible);
      continue;
    }
    ++feasible;
    ASSERT_EQ(r.status, SolveStatus::Optimal);
    ASSERT_TRUE(r.found_feasible);
    const ValidationReport report = validate(m, r.route);
    ASSERT_TRUE(report.ok()) << report.summary();
    EXPECT_NEAR(report.weight, optimum, 1e-6);
    EXPECT_NEAR(r.bound, optimum, 1e-6);
  }
  EXPECT_GT(feasible, count / 4);  // the generator must not make only infeasible missions
}

TEST(ExactPlanner, EdgeProfitPathsMatchBruteForce) { check_against_brute_force({.n = 7}, 100, 30); }

TEST(ExactPlanner, NodeAndEdgeProfitsMatchBruteForce) {
  check_against_brute_force({.n = 7, .node_tasks = true}, 200, 25);
}

TEST(ExactPlanner, NodeProfitsOnlyMatchBruteForce) {
  check_against_brute_force(
      {.n = 8, .edge_probability = 0.8, .edge_tasks = false, .node_tasks = true}, 300, 20);
}

TEST(ExactPlanner, ClosedToursMatchBruteForce) {
  check_against_brute_force({.n = 7, .closed = true}, 400, 25);
  check_against_brute_force({.n = 7, .node_tasks = true, .closed = true}, 450, 15);
}

TEST(ExactPlanner, AllowTransitMatchesBruteForce) {
  check_against_brute_force({.n = 6, .allow_transit = true}, 500, 25);
  check_against_brute_force({.n = 6, .node_tasks = true, .closed = true, .allow_transit = true},
                            550, 15);
}

TEST(ExactPlanner, AsymmetricTimesMatchBruteForce) {
  check_against_brute_force({.n = 6, .asymmetric = true}, 600, 25);
  check_against_brute_force({.n = 6, .closed = true, .asymmetric = true}, 650, 20);
  check_against_brute_force({.n = 6, .node_tasks = true, .allow_transit = true, .asymmetric = true},
                            700, 15);
}

TEST(ExactPlanner, SparseGraphsMatchBruteForce) {
  check_against_brute_force({.n = 8, .edge_probability = 0.35}, 800, 25);
  check_against_brute_force({.n = 8, .edge_probability = 0.4, .closed = true}, 850, 15);
}

// CBC's own heuristics and strong branching propose incumbents the LP rows alone accept;
// the guard must reject the ones that are not routes.
TEST(ExactPlanner, GuardedCbcHeuristicsMatchBruteForce) {
  const PlannerParams cbc = {{"heuristics", "true"}, {"strong", "5"}, {"warm_start", "false"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 1000, 20, cbc);
  check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 1100, 15, cbc);
}

// Every switch of a bound-affecting feature must keep the search exact: CBC's node order,
// root reduced-cost fixing, blossom cuts.
TEST(ExactPlanner, FeatureSwitchesMatchBruteForce) {
  const PlannerParams plain = {
      {"best_first", "false"}, {"rc_fixing", "false"}, {"blossom", "false"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 1200, 15, plain);
  check_against_brute_force({.n = 7, .closed = true}, 1300, 15, plain);
  const PlannerParams blossom_only = {{"rc_fixing", "false"}, {"warm_start", "false"}};
  check_against_brute_force({.n = 8, .edge_tasks = false, .node_tasks = true, .closed = true}, 1400,
                            15, blossom_only);
  // Exact blossoms without root fixing (which also drops the fixed columns from CBC's LP).
  const PlannerParams exact_no_fixing = {{"blossom_exact", "true"}, {"rc_fixing", "false"}};
  check_against_brute_force({.n = 7, .closed = true}, 1700, 15, exact_no_fixing);
  // Blossoms separated with the GSECs from the first root round, on both trees.
  for (const char* own_tree : {"false", "true"}) {
    const PlannerParams combined = {{"blossoms_with_gsecs", "0"}, {"own_tree", own_tree}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 1800, 15, combined);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 1850, 15, combined);
  }
  // The root loop on the dense LP before CBC's tree, and on CLP before the own one.
  for (const auto& [own_tree, dense_root] : {std::pair{"false", "1"}, std::pair{"true", "0"}}) {
    const PlannerParams root = {{"own_tree", own_tree}, {"dense_root", dense_root}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 1900, 15, root);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 1950, 15, root);
  }
  // Escalation after one node to the strong-branching search without priorities (two CBC
  // searches, the second from the first's incumbent), fixed branching choices, no exact
  // blossoms, exact blossoms at the root only.
  const PlannerParams escalate = {{"escalate", "1"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 2400, 15, escalate);
  check_against_brute_force({.n = 8, .edge_tasks = false, .node_tasks = true, .closed = true}, 2500,
                            15, escalate);
  check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 2550, 10, escalate);
  const PlannerParams branching = {{"strong", "5"}, {"y_first", "0"}, {"blossom_exact", "false"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 2600, 15, branching);
  check_against_brute_force({.n = 7, .closed = true}, 2650, 15, branching);
  const PlannerParams root_exact = {{"blossom_exact_tree", "0"}, {"y_first", "1"}, {"strong", "0"}};
  check_against_brute_force({.n = 8, .edge_tasks = false, .node_tasks = true, .closed = true}, 2700,
                            15, root_exact);
  // Slack root cuts purged from the first round on (a long root loop's purge, every 10 rounds).
  const PlannerParams purge = {{"purge_from", "1"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 2800, 15, purge);
  check_against_brute_force({.n = 8, .edge_tasks = false, .node_tasks = true, .closed = true}, 2850,
                            15, purge);
  // Slack cuts dropped from the dense root loop after every round (above 1 row), and never.
  for (const char* rows : {"1", "0"}) {
    const PlannerParams dense_purge = {{"dense_purge", rows}, {"warm_start", "false"}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 2870, 15, dense_purge);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 2890, 10, dense_purge);
  }
  // The warm route only as CBC's cutoff (as when root fixing removed one of its columns).
  const PlannerParams cutoff_only = {{"warm_incumbent", "false"}};
  check_against_brute_force({.n = 8, .node_tasks = true}, 1900, 15, cutoff_only);
  check_against_brute_force({.n = 7, .closed = true}, 1950, 15, cutoff_only);
}

// The own tree (one LP solve a node: tour merging's), on its dense LP and on CLP, keeps the
// search exact on every kind of mission, with and without the `auto` warm start.
TEST(ExactPlanner, OwnTreeMatchesBruteForce) {
  for (const char* dense : {"true", "false"}) {
    SCOPED_TRACE(fmt::format("dense_lp {}", dense));
    const PlannerParams own_tree = {{"own_tree", "true"}, {"dense_lp", dense}};
    check_against_brute_force({.n = 7}, 3000, 20, own_tree);
    check_against_brute_force({.n = 8, .node_tasks = true}, 3100, 15, own_tree);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 3200, 15, own_tree);
    check_against_brute_force({.n = 6, .node_tasks = true, .allow_transit = true}, 3300, 15,
                              own_tree);
    check_against_brute_force({.n = 8, .edge_probability = 0.4}, 3400, 15, own_tree);
    check_against_brute_force(
        {.n = 8, .edge_probability = 0.8, .edge_tasks = false, .node_tasks = true, .closed = true},
        3500, 15, own_tree);
    const PlannerParams cold = {
        {"own_tree", "true"}, {"dense_lp", dense}, {"warm_start", "false"}, {"y_first", "0"}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 3600, 15, cold);
    check_against_brute_force({.n = 7, .closed = true}, 3700, 15, cold);
  }
}

// Two workers sharing the own tree's open nodes (tour merging on two threads) keep it exact.
TEST(ExactPlanner, OwnTreeOnTwoThreadsMatchesBruteForce) {
  SolveOptions two;
  two.threads = 2;
  for (const char* dense : {"true", "false"}) {
    SCOPED_TRACE(fmt::format("dense_lp {}", dense));
    const PlannerParams cold = {
        {"own_tree", "true"}, {"dense_lp", dense}, {"warm_start", "false"}, {"y_first", "0"}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 3800, 15, cold, two);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 3900, 15, cold, two);
    check_against_brute_force({.n = 8, .edge_probability = 0.4}, 4000, 15, cold, two);
  }
}

// The root LP started on a small core (each waypoint's most profitable edge, or one given
// edge) prices the other edges in: still the optimum and its proof, on every kind of mission,
// on CBC's tree and on the own one (one and two threads).
TEST(ExactPlanner, RootLpFromACoreMatchesBruteForce) {
  for (const char* own_tree : {"false", "true"}) {
    SCOPED_TRACE(fmt::format("own_tree {}", own_tree));
    const PlannerParams core = {{"core", "1"}, {"own_tree", own_tree}};
    check_against_brute_force({.n = 7}, 4300, 20, core);
    check_against_brute_force({.n = 8, .node_tasks = true}, 4400, 15, core);
    check_against_brute_force({.n = 7, .closed = true, .asymmetric = true}, 4500, 15, core);
    check_against_brute_force({.n = 6, .node_tasks = true, .allow_transit = true}, 4600, 15, core);
    check_against_brute_force({.n = 8, .edge_probability = 0.5}, 4700, 15, core);
    const PlannerParams cold = {
        {"core", "1"}, {"own_tree", own_tree}, {"warm_start", "false"}, {"y_first", "0"}};
    check_against_brute_force({.n = 8, .node_tasks = true}, 4800, 15, cold);
    SolveOptions two;
    two.threads = 2;
    check_against_brute_force({.n = 7, .closed = true}, 4900, 15, cold, two);
    ExactRequest one_edge;
    one_edge.core_edges = {0};
    check_against_brute_force({.n = 8}, 5000, 15, {{"own_tree", own_tree}, {"warm_start", "false"}},
                              {}, one_edge);
  }
}

// ExactRequest::core_only (tour merging's merges priced on their unions): the search is
// over the core and the edges its root LP prices in, so an optimal result lies between the
// core's own optimum and the mission's, and on some missions pricing brings in a leg the
// core lacks: the result then beats the core's optimum, which no search on it alone could.
TEST(ExactPlanner, CoreOnlySearchesTheCoreAndWhatItsRootLpPricesIn) {
  int optimal = 0;
  int beat = 0;
  const RandomKind kinds[] = {{.n = 8}, {.n = 8, .node_tasks = true}, {.n = 7, .closed = true}};
  for (const RandomKind& kind : kinds) {
    for (std::uint64_t seed = 5100; seed < 5120; ++seed) {
      const Mission m(test_exact::random_spec(kind, seed));
      const double optimum = BruteForce(m).solve();
      if (optimum == -kInfinity) continue;
      // Every waypoint's most profitable edge, ranked at the optimum's rate.
      ExactRequest request;
      request.core_edges = profitable_edges(m, 1, optimum / m.time_available());
      request.core_only = true;
      const double core_optimum =
          BruteForce(merge::union_mission(m, {}, request.core_edges)).solve();
      for (const char* own_tree : {"false", "true"}) {
        SCOPED_TRACE(fmt::format("seed {} closed {} nodes {} own_tree {}", seed, kind.closed,
                                 kind.node_tasks, own_tree));
        const SolveResult r =
            solve_exact(m, {{"warm_start", "false"}, {"own_tree", own_tree}}, {}, request);
        if (!r.found_feasible) {
          // Only when the core has no route either (a tour's core holds no shortest path).
          EXPECT_EQ(core_optimum, -kInfinity);
          EXPECT_EQ(r.status, SolveStatus::Infeasible);
          continue;
        }
        const ValidationReport report = validate(m, r.route);
        ASSERT_TRUE(report.ok()) << report.summary();
        EXPECT_LE(report.weight, optimum + 1e-6);
        EXPECT_GE(r.bound, report.weight - 1e-6);
        if (r.status != SolveStatus::Optimal) continue;
        ++optimal;
        EXPECT_GE(report.weight, core_optimum - 1e-6);
        if (report.weight > core_optimum + 1e-6) ++beat;
      }
    }
  }
  EXPECT_GT(optimal, 40);
  EXPECT_GT(beat, 0);
}

// A route handed in when the root loop ends (ExactRequest::root_incumbent, tour merging's
// search beside the root) is asked for once; an optimal one, an invalid one or none leaves
// the search exact.
TEST(ExactPlanner, RootIncumbentIsAskedOnceAndKeepsTheSearchExact) {
  int feasible = 0;
  for (std::uint64_t seed = 4100; seed < 4115; ++seed) {
    const Mission m(test_exact::random_spec({.n = 8, .node_tasks = true}, seed));
    const double optimum = BruteForce(m).solve();
    if (optimum == -kInfinity) continue;
    ++feasible;
    const SolveResult first = solve_exact(m, StopCondition{}, {{"warm_start", "false"}});
    ASSERT_EQ(first.status, SolveStatus::Optimal);
    Route invalid = first.route;
    invalid.nodes.push_back(invalid.nodes.front());  // revisits the start: not a route
    ASSERT_FALSE(validate(m, invalid).ok());
    for (const std::optional<Route>& handed :
         {std::optional<Route>(first.route), std::optional<Route>(invalid),
          std::optional<Route>()}) {
      for (const char* own_tree : {"false", "true"}) {
        SCOPED_TRACE(
            fmt::format("seed {} own_tree {} handed {}", seed, own_tree, handed.has_value()));
        int asked = 0;
        ExactRequest request;
        request.root_incumbent = [&] {
          ++asked;
          return handed;
        };
        const SolveResult r =
            solve_exact(m, {{"warm_start", "false"}, {"own_tree", own_tree}}, {}, request);
        EXPECT_EQ(asked, 1);
        ASSERT_EQ(r.status, SolveStatus::Optimal);
        const ValidationReport report = validate(m, r.route);
        ASSERT_TRUE(report.ok()) << report.summary();
        EXPECT_NEAR(report.weight, optimum, 1e-6);
      }
    }
  }
  EXPECT_GT(feasible, 3);
}

// A larger tree: OPLib berlin52-gen4-60 from a warm start of 2085 (optimum 2089), whose
// LPs gain and lose many cuts on the way.
TEST(ExactPlanner, OwnTreeProvesAnOplibOptimum) {
  const Mission m = load_problem(std::string(AUVPLAN_TEST_DATA) + "/good/berlin52-gen4-60.oplib");
  const Route warm = berlin52_route_of_2085(m);
  SolveOptions options;
  options.warm_start = warm;
  for (const int threads : {1, 2}) {
    for (const char* dense : {"true", "false"}) {
      SCOPED_TRACE(fmt::format("dense_lp {}, {} threads", dense, threads));
      options.threads = threads;
      const SolveResult r = solve_exact(
          m, StopCondition{}, {{"warm_start", "false"}, {"own_tree", "true"}, {"dense_lp", dense}},
          options);
      EXPECT_EQ(r.status, SolveStatus::Optimal);
      EXPECT_NEAR(validate(m, r.route).weight, 2089.0, 1e-9);
      EXPECT_NEAR(r.bound, 2089.0, 1e-9);
    }
  }
}

// A paper-style union graph (100 waypoints, about 7 % of G2's edges, as tour merging's
// unions): its root LP has 154 and 168 rows, which the own tree's nodes solve on the dense LP
// (up to 300 rows), on one and two threads, to CBC's optimum.
TEST(ExactPlanner, OwnTreeOnDenseLpsOfUnionSizeMatchesCbc) {
  for (const std::uint64_t seed : {6U, 9U}) {
    MissionSpec spec = test_exact::paper_spec(100, seed);
    Rng rng(seed + 100);
    std::erase_if(spec.edges, [&](const EdgeSpec&) { return !rng.chance(0.07); });
    const Mission m(spec);
    const SolveResult cbc = solve_exact(m, StopCondition{}, {{"warm_start", "false"}});
    ASSERT_EQ(cbc.status, SolveStatus::Optimal);
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(fmt::format("seed {}, {} threads", seed, threads));
      SolveOptions options;
      options.threads = threads;
      options.verbose = true;
      testing::internal::CaptureStderr();
      const SolveResult own_tree =
          solve_exact(m, StopCondition{}, {{"warm_start", "false"}, {"own_tree", "true"}}, options);
      const std::string log = testing::internal::GetCapturedStderr();
      EXPECT_NE(log.find("own tree on dense LPs"), std::string::npos) << log;
      ASSERT_EQ(own_tree.status, SolveStatus::Optimal);
      const ValidationReport report = validate(m, own_tree.route);
      ASSERT_TRUE(report.ok()) << report.summary();
      EXPECT_NEAR(report.weight, validate(m, cbc.route).weight, 1e-6);
    }
  }
}

// Stopped by a node limit, the own tree returns its best route and a valid bound (the
// optimum, 2089, is never above it), on both LPs; a time limit alike.
TEST(ExactPlanner, OwnTreeStoppedEarlyKeepsAValidBound) {
  const Mission m = load_problem(std::string(AUVPLAN_TEST_DATA) + "/good/berlin52-gen4-60.oplib");
  SolveOptions options;
  options.warm_start = berlin52_route_of_2085(m);
  for (const int threads : {1, 2})
    for (const char* dense : {"true", "false"}) {
      SCOPED_TRACE(fmt::format("dense_lp {}, {} threads", dense, threads));
      options.threads = threads;
      const PlannerParams own_tree = {
          {"warm_start", "false"}, {"own_tree", "true"}, {"dense_lp", dense}};
      StopCondition nodes;
      nodes.with_max_iterations(5);
      StopCondition clock;
      clock.with_time_limit(0.02);
      for (const StopCondition& stop : {nodes, clock}) {
        const SolveResult r = solve_exact(m, stop, own_tree, options);
        ASSERT_TRUE(r.found_feasible);
        const ValidationReport report = validate(m, r.route);
        ASSERT_TRUE(report.ok()) << report.summary();
        EXPECT_GE(report.weight, 2085.0 - 1e-9);
        EXPECT_EQ(r.status, SolveStatus::Feasible);
        EXPECT_GE(r.bound, 2089.0 - 1e-9);
        EXPECT_TRUE(std::isfinite(r.bound));
      }
      EXPECT_LE(solve_exact(m, nodes, own_tree, options).iterations, 5);
    }
}

// Integral weights: root fixing and CBC's cutoff use "a better route is worth at least one
// more"; node-profit-only missions with integer profits exercise it.
TEST(ExactPlanner, IntegralWeightsMatchBruteForce) {
  check_against_brute_force(
      {.n = 8, .edge_probability = 0.8, .edge_tasks = false, .node_tasks = true, .closed = true},
      1800, 20);
}

TEST(ExactPlanner, MissionWithNoRouteInTimeIsInfeasible) {
  MissionSpec spec = test_exact::random_spec({.n = 6, .edge_probability = 1.0}, 7);
  spec.time_available = 1.0;  // no leg is that short
  const Mission path(spec);
  const SolveResult r = solve_exact(path);
  EXPECT_EQ(r.status, SolveStatus::Infeasible);
  EXPECT_FALSE(r.found_feasible);

  spec.destination = spec.start;
  const Mission tour(spec);
  const SolveResult t = solve_exact(tour);
  EXPECT_EQ(t.status, SolveStatus::Infeasible);
  EXPECT_FALSE(t.found_feasible);
}

TEST(ExactPlanner, DisconnectedDestinationIsInfeasible) {
  MissionSpec spec = test_exact::random_spec({.n = 5, .edge_probability = 1.0}, 9);
  std::erase_if(spec.edges, [&](const EdgeSpec& e) {
    return e.from == spec.destination || e.to == spec.destination;
  });
  spec.time_available = 1e6;
  const Mission m(spec);
  EXPECT_EQ(solve_exact(m).status, SolveStatus::Infeasible);
}

TEST(ExactPlanner, TourNeedsThreeWaypoints) {
  // Only the triangle-free star around the start: [s, a, s] repeats an edge, so no tour.
  MissionSpec spec = test_exact::random_spec({.n = 4, .edge_probability = 0.0}, 11);
  spec.destination = spec.start;
  spec.time_available = 1e6;
  for (const char* to : {"w1", "w2", "w3"}) spec.edges.push_back({"w0", to, TaskSpec{"", 5, 1, 0}});
  const Mission star(spec);
  EXPECT_EQ(solve_exact(star).status, SolveStatus::Infeasible);
  spec.edges.push_back({"w1", "w2", TaskSpec{"", 1, 1, 0}});
  const Mission triangle(spec);
  const SolveResult r = solve_exact(triangle);
  ASSERT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_NEAR(validate(triangle, r.route).weight, 11.0, 1e-9);
}

TEST(ExactPlanner, TimeLimitedRunReturnsValidRouteAndBound) {
  const Mission m(test_exact::paper_spec(40, 3));
  StopCondition stop;
  stop.with_time_limit(0.05);
  const SolveResult r = solve_exact(m, stop);
  ASSERT_TRUE(r.found_feasible);
  const ValidationReport report = validate(m, r.route);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_TRUE(r.status == SolveStatus::Feasible || r.status == SolveStatus::Optimal);
  EXPECT_GE(r.bound, report.weight - 1e-9);
  EXPECT_TRUE(std::isfinite(r.bound));
}

TEST(ExactPlanner, CancelFlagStopsWithValidRouteAndBound) {
  const Mission m(test_exact::paper_spec(40, 5));
  const std::atomic<bool> cancel{true};
  StopCondition stop;
  stop.with_cancel_flag(&cancel);
  const SolveResult r = solve_exact(m, stop, {{"warm_start", "false"}});
  ASSERT_TRUE(r.found_feasible);  // at least the shortest path
  const ValidationReport report = validate(m, r.route);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_GE(r.bound, report.weight - 1e-9);
}

TEST(ExactPlanner, WarmStartIsNeverLost) {
  const Mission m(test_exact::random_spec({.n = 7}, 123));
  const SolveResult first = solve_exact(m);
  ASSERT_EQ(first.status, SolveStatus::Optimal);
  SolveOptions options;
  options.warm_start = first.route;
  const SolveResult again =
      solve_exact(m, StopCondition{}, {{"heuristics", "true"}, {"strong", "5"}}, options);
  ASSERT_EQ(again.status, SolveStatus::Optimal);
  EXPECT_NEAR(validate(m, again.route).weight, validate(m, first.route).weight, 1e-9);
}

TEST(ExactPlanner, WithoutWarmStartOrHeuristicsStillOptimal) {
  const PlannerParams bare = {{"warm_start", "false"}, {"heuristics", "false"}, {"strong", "0"}};
  for (std::uint64_t seed = 900; seed < 910; ++seed) {
    const Mission m(test_exact::random_spec({.n = 7, .node_tasks = true}, seed));
    const double optimum = BruteForce(m).solve();
    const SolveResult r = solve_exact(m, StopCondition{}, bare);
    if (optimum == -kInfinity) {
      EXPECT_EQ(r.status, SolveStatus::Infeasible);
      continue;
    }
    ASSERT_EQ(r.status, SolveStatus::Optimal) << seed;
    EXPECT_NEAR(validate(m, r.route).weight, optimum, 1e-6) << seed;
  }
}

// OPLib berlin52-gen4-60 (optimum 2089) from a route of 2085: in CBC's tree an integral LP
// that is not a route reaches the guard, which kills it, and CBC fathoms that node with the
// subtree holding the optimum. Reported as "optimal 2085" before the planner learnt to
// search again when a killed candidate outweighs its best route.
TEST(ExactPlanner, KilledCandidateDoesNotLoseTheOptimum) {
  const Mission m = load_problem(std::string(AUVPLAN_TEST_DATA) + "/good/berlin52-gen4-60.oplib");
  const Route warm = berlin52_route_of_2085(m);
  ASSERT_NEAR(validate(m, warm).weight, 2085.0, 1e-9);
  SolveOptions options;
  options.warm_start = warm;  // and no `auto` run: the same search every time
  const SolveResult r = solve_exact(m, StopCondition{}, {{"warm_start", "false"}}, options);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_NEAR(validate(m, r.route).weight, 2089.0, 1e-9);
  EXPECT_NEAR(r.bound, 2089.0, 1e-9);
}

// From berlin52-gen4-60's optimum (2089) as the warm start, CBC's searches keep killing an
// integral non-route of 2090, fathoming its node each time; after three searches again the
// own tree, which cuts such a point off instead, ends the proof (before: "feasible", bound
// 2090).
TEST(ExactPlanner, CbcLosingHeavierCandidatesHandsTheProofToTheOwnTree) {
  const Mission m = load_problem(std::string(AUVPLAN_TEST_DATA) + "/good/berlin52-gen4-60.oplib");
  Route warm;
  for (const int id : {1,  22, 18, 3,  21, 30, 23, 20, 50, 16, 47, 26, 27, 28, 25, 4,  6,  5, 24,
                       37, 44, 34, 35, 36, 39, 40, 38, 15, 43, 10, 8,  41, 19, 45, 32, 49, 1}) {
    warm.nodes.push_back(m.find(std::to_string(id)));
  }
  ASSERT_NEAR(validate(m, warm).weight, 2089.0, 1e-9);
  SolveOptions options;
  options.warm_start = warm;
  options.verbose = true;
  testing::internal::CaptureStderr();
  const SolveResult r = solve_exact(m, StopCondition{}, {{"warm_start", "false"}}, options);
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("searched again 3 times"), std::string::npos) << log;
  EXPECT_EQ(r.status, SolveStatus::Optimal) << log;
  EXPECT_NEAR(validate(m, r.route).weight, 2089.0, 1e-9);
  EXPECT_NEAR(r.bound, 2089.0, 1e-9);
}

TEST(ExactPlanner, RejectsUnknownAndOutOfRangeParameters) {
  EXPECT_THROW(make_planner("exact", {{"no_such_key", "1"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"gap", "2"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"strong", "x"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"y_first", "2"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"escalate", "0"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"purge_from", "0"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"core", "-2"}}), InputError);
  EXPECT_THROW(make_planner("exact", {{"blossoms_with_gsecs", "-2"}}), InputError);
}

// The --verbose summary of one run.
std::string exact_log(const Mission& m, const StopCondition& stop, const PlannerParams& params,
                      SolveOptions options = {}) {
  options.verbose = true;
  testing::internal::CaptureStdout();  // CBC's log, at level 1 with --verbose
  testing::internal::CaptureStderr();
  solve_exact(m, stop, params, options);
  testing::internal::GetCapturedStdout();
  return testing::internal::GetCapturedStderr();
}

// core -1 (automatic) starts the root LP on a core on a mission of more than 2000 edges (a
// paper-style mission of 100 waypoints has 4950), core 0 on every edge, core 3 on a core.
TEST(ExactPlanner, CoreKeyChoosesTheRootLpsStartingEdges) {
  const Mission m(test_exact::paper_spec(100, 2));
  ASSERT_GT(m.edges().size(), 2000U);
  StopCondition one_node;
  one_node.with_max_iterations(1);
  const PlannerParams cold = {{"warm_start", "false"}};
  auto with = [&](const char* core) {
    PlannerParams p = cold;
    p["core"] = core;
    return exact_log(m, one_node, p);
  };
  const std::string automatic = with("-1");
  EXPECT_NE(automatic.find("root LP from"), std::string::npos) << automatic;
  const std::string every = with("0");
  EXPECT_EQ(every.find("root LP from"), std::string::npos) << every;
  const std::string three = with("3");
  EXPECT_NE(three.find("root LP from"), std::string::npos) << three;
}

// gap 0.01 stops the search within 1 % of its bound: from berlin52-gen4-60's 2085 (the
// optimum 2089 is 0.2 % above) fewer nodes than the proof takes, and no proof.
TEST(ExactPlanner, GapKeyStopsWithinTheGap) {
  const Mission m = load_problem(std::string(AUVPLAN_TEST_DATA) + "/good/berlin52-gen4-60.oplib");
  SolveOptions options;
  options.warm_start = berlin52_route_of_2085(m);
  const SolveResult proof = solve_exact(m, StopCondition{}, {{"warm_start", "false"}}, options);
  ASSERT_EQ(proof.status, SolveStatus::Optimal);
  const SolveResult gap =
      solve_exact(m, StopCondition{}, {{"warm_start", "false"}, {"gap", "0.01"}}, options);
  ASSERT_TRUE(gap.found_feasible);
  const double weight = validate(m, gap.route).weight;
  EXPECT_GE(gap.bound, 2089.0 - 1e-9);
  EXPECT_LE(gap.bound - weight, 0.01 * gap.bound + 1e-9);
  EXPECT_LT(gap.iterations, proof.iterations);
}

// log 1 prints CBC's own log; log 0 (the default) prints none of it.
TEST(ExactPlanner, LogKeyPrintsCbcsLog) {
  const Mission m(test_exact::random_spec({.n = 8, .node_tasks = true}, 4101));
  auto output = [&](const char* level) {
    testing::internal::CaptureStdout();
    testing::internal::CaptureStderr();
    solve_exact(m, StopCondition{}, {{"warm_start", "false"}, {"log", level}});
    return testing::internal::GetCapturedStdout() + testing::internal::GetCapturedStderr();
  };
  EXPECT_NE(output("1").find("Cbc"), std::string::npos);
  EXPECT_EQ(output("0").find("Cbc"), std::string::npos);
}

// Paper-style G1/G2 proof times, run only on demand (AUVPLAN_EXACT_BENCH=1): prints, never
// asserts on time. Seeds 1-10 of test_exact::paper_spec.
TEST(ExactPlannerBench, PaperMissions) {
  const char* env = std::getenv("AUVPLAN_EXACT_BENCH");
  if (env == nullptr) GTEST_SKIP() << "set AUVPLAN_EXACT_BENCH=1 (or =50 / =100) to run";
  const std::string which = env;
  // AUVPLAN_EXACT_BENCH_PARAMS="key=value,key=value": planner parameters for the run.
  PlannerParams params;
  if (const char* extra = std::getenv("AUVPLAN_EXACT_BENCH_PARAMS"); extra != nullptr) {
    std::string list = extra;
    std::size_t at = 0;
    while (at < list.size()) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      const std::string item = list.substr(at, comma - at);
      const std::size_t eq = item.find('=');
      if (eq != std::string::npos) params[item.substr(0, eq)] = item.substr(eq + 1);
      at = comma + 1;
    }
  }
  for (const int n : {50, 100}) {
    if (which != "1" && which != std::to_string(n)) continue;
    std::vector<double> times;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const Mission m(test_exact::paper_spec(n, seed));
      StopCondition stop;
      stop.with_time_limit(n == 50 ? 120.0 : 300.0);
      const SolveResult r = solve_exact(m, stop, params);
      ASSERT_TRUE(r.found_feasible);
      const ValidationReport report = validate(m, r.route);
      ASSERT_TRUE(report.ok()) << report.summary();
      times.push_back(r.seconds);
      std::printf("G%d seed %2d: %-8s weight %.4f bound %.4f  %6.2f s  %lld nodes  %zu waypoints\n",
                  n == 50 ? 1 : 2, static_cast<int>(seed), to_string(r.status), report.weight,
                  r.bound, r.seconds, static_cast<long long>(r.iterations), r.route.nodes.size());
    }
    std::sort(times.begin(), times.end());
    std::printf("G%d median %.2f s, max %.2f s\n", n == 50 ? 1 : 2, 0.5 * (times[4] + times[5]),
                times.back());
  }
}

}  // namespace
}  // namespace auvplan
