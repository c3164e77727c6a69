// The auto planner against exhaustive enumeration, and its contract: validated routes,
// transit legs, directed times, warm start, determinism, infeasible missions, parameters.
#include "auvplan/planners/search/iterated_local_search.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "planners/search/search_fixtures.hpp"

namespace auvplan::search {
namespace {

using testing::brute_force_weight;
using testing::random_mission;
using testing::RandomMissionOptions;

SolveResult solve(const Mission& m, std::int64_t iterations, std::uint64_t seed = 1,
                  int threads = 1, std::optional<Route> warm = std::nullopt,
                  const PlannerParams& params = {}) {
  auto planner = make_iterated_local_search(params);
  StopCondition stop;
  stop.with_max_iterations(iterations);
  SolveOptions o;
  o.seed = seed;
  o.threads = threads;
  o.warm_start = std::move(warm);
  return planner->solve(m, stop, o);
}

/// A random 30-waypoint mission whose budget fits about a third of its legs.
Mission thirty_waypoints(std::uint64_t seed) {
  RandomMissionOptions o;
  o.waypoints = 30;
  o.budget_share = 0.3;
  return random_mission(seed, o);
}

/// Solves `count` random missions and compares with brute force: never above the optimum,
/// equal to it on all but `misses` of them.
void expect_optimal(const RandomMissionOptions& o, int count, std::uint64_t salt, int misses = 0,
                    const PlannerParams& params = {}, std::int64_t iterations = 60) {
  int missed = 0;
  for (int k = 0; k < count; ++k) {
    const Mission m = random_mission(salt * 1000 + static_cast<std::uint64_t>(k), o);
    const double best = brute_force_weight(m);
    const SolveResult r =
        solve(m, iterations, static_cast<std::uint64_t>(k) + 1, 1, std::nullopt, params);
    const ValidationReport v = validate(m, r.route);
    if (best < 0.0) {
      EXPECT_FALSE(r.found_feasible) << "mission " << k;
      continue;
    }
    ASSERT_TRUE(r.found_feasible) << "mission " << k;
    EXPECT_EQ(r.status, SolveStatus::Feasible);
    ASSERT_TRUE(v.ok()) << "mission " << k << ": " << v.summary();
    EXPECT_LE(v.weight, best + 1e-6) << "mission " << k;
    if (v.weight < best - 1e-6) ++missed;
  }
  EXPECT_LE(missed, misses) << "salt " << salt;
}

TEST(IteratedLocalSearch, PathWithEdgeTasksIsOptimal) { expect_optimal({}, 30, 1); }

TEST(IteratedLocalSearch, ClosedTourIsOptimal) {
  RandomMissionOptions o;
  o.tour = true;
  expect_optimal(o, 30, 2);
}

TEST(IteratedLocalSearch, SparseGraphIsOptimal) {
  RandomMissionOptions o;
  o.waypoints = 8;
  o.density = 0.45;
  expect_optimal(o, 30, 3);
  o.tour = true;
  expect_optimal(o, 30, 4);
}

// Degree about 3: single removals and insertions rarely exist, so the search relies on
// paths of 2-3 waypoints inserted into a leg or replacing 1-2 waypoints, and on dropping
// runs whose ends are joined. Known misses: 4 and 2 of 20 (10 and 4 before those moves),
// local optima that even 600 iterations do not leave.
TEST(IteratedLocalSearch, VerySparseGraphsAreNearlyOptimal) {
  RandomMissionOptions o;
  o.waypoints = 11;
  o.density = 0.3;
  o.budget_share = 0.6;
  expect_optimal(o, 20, 14, 4, {}, 600);
  o.node_tasks = true;
  o.tour = true;
  expect_optimal(o, 20, 15, 2, {}, 600);
}

TEST(IteratedLocalSearch, NodeAndEdgeProfitsAreOptimal) {
  RandomMissionOptions o;
  o.node_tasks = true;
  expect_optimal(o, 30, 5);
  o.edge_tasks = false;
  o.tour = true;
  expect_optimal(o, 30, 6);
}

// Moves on runs of two waypoints are automatic with edge profits only: forced on and off
// they must still give valid, optimal routes everywhere.
TEST(IteratedLocalSearch, RunMovesOnAndOffAreOptimal) {
  RandomMissionOptions o;
  expect_optimal(o, 20, 11, 0, {{"run_moves", "0"}});
  o.node_tasks = true;
  o.edge_tasks = false;
  expect_optimal(o, 20, 12, 0, {{"run_moves", "1"}});
  o.tour = true;
  o.allow_transit = true;
  o.edge_tasks = true;
  o.waypoints = 6;
  expect_optimal(o, 20, 13, 0, {{"run_moves", "1"}});
}

TEST(IteratedLocalSearch, TransitLegsAreOptimal) {
  RandomMissionOptions o;
  o.allow_transit = true;
  o.waypoints = 6;
  expect_optimal(o, 30, 7);
  o.tour = true;
  expect_optimal(o, 20, 8);
}

TEST(IteratedLocalSearch, DirectedTimesAreOptimal) {
  RandomMissionOptions o;
  o.directed = true;
  // Known miss: mission 29 has a local optimum (12.75 vs 13.12) the search does not leave.
  expect_optimal(o, 30, 9, 1);
  o.tour = true;
  o.allow_transit = true;
  o.waypoints = 6;
  expect_optimal(o, 20, 10);
}

/// w0 -> w1 -> w2 on a line, 100 s a leg; the long task on w0-w1 does not fit, so the
/// vehicle must pass that leg in transit to do the task on w1-w2.
TEST(IteratedLocalSearch, PassesThroughInTransitWhenTheTaskDoesNotFit) {
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 350.0;
  s.allow_transit = true;
  for (int i = 0; i < 3; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = 100.0 * i;
    s.waypoints.push_back(w);
  }
  TaskSpec slow{"slow", 9.0, 1.0, 500.0};
  TaskSpec quick{"quick", 4.0, 2.0, 100.0};
  s.edges = {{"w0", "w1", slow}, {"w1", "w2", quick}};
  s.start = "w0";
  s.destination = "w2";
  const Mission m(std::move(s));
  const SolveResult r = solve(m, 20);
  ASSERT_TRUE(r.found_feasible);
  const ValidationReport v = validate(m, r.route);
  ASSERT_TRUE(v.ok()) << v.summary();
  EXPECT_EQ(r.route.nodes, (std::vector<NodeIndex>{0, 1, 2}));
  EXPECT_EQ(r.route.transit, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_DOUBLE_EQ(v.weight, 2.0);
  EXPECT_DOUBLE_EQ(v.travel_time, 300.0);
}

TEST(IteratedLocalSearch, NeverMarksTransitWithoutAllowTransit) {
  RandomMissionOptions o;
  o.waypoints = 10;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const Mission m = random_mission(500 + k, o);
    const SolveResult r = solve(m, 30);
    EXPECT_TRUE(r.route.transit.empty());
  }
}

TEST(IteratedLocalSearch, WarmStartIsRepairedAndNeverWorsened) {
  RandomMissionOptions o;
  o.waypoints = 12;
  o.budget_share = 0.3;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const Mission m = random_mission(700 + k, o);
    const SolveResult first = solve(m, 40);
    ASSERT_TRUE(first.found_feasible);
    const double w0 = validate(m, first.route).weight;
    // Re-planning from the previous plan.
    const SolveResult again = solve(m, 5, 2, 1, first.route);
    ASSERT_TRUE(validate(m, again.route).ok());
    EXPECT_GE(validate(m, again.route).weight, w0 - 1e-9);
    // A previous plan that visits everything (over time) and repeats waypoints.
    Route all;
    for (NodeIndex v = 0; v < static_cast<NodeIndex>(m.size()); ++v) all.nodes.push_back(v);
    all.nodes.push_back(3);
    all.nodes.push_back(m.destination());
    const SolveResult repaired = solve(m, 5, 3, 1, all);
    ASSERT_TRUE(repaired.found_feasible);
    EXPECT_TRUE(validate(m, repaired.route).ok()) << validate(m, repaired.route).summary();
    // Garbage: unknown indices only.
    Route junk;
    junk.nodes = {-4, 999, 12345};
    EXPECT_TRUE(validate(m, solve(m, 5, 4, 1, junk).route).ok());
  }
}

TEST(IteratedLocalSearch, WarmStartedPoolGrowsFromASingleRoute) {
  // Warm-started, the pool holds the warm route alone for `warm_grow` iterations: a run
  // shorter than that is plain ILS (pool 1), and a pool filled at once is another search.
  const Mission m = thirty_waypoints(4343);
  const SolveResult first = solve(m, 1);
  ASSERT_TRUE(first.found_feasible);
  const SolveResult slow = solve(m, 60, 5, 1, first.route, {{"warm_grow", "1000"}});
  const SolveResult ils = solve(m, 60, 5, 1, first.route, {{"pool", "1"}});
  EXPECT_EQ(slow.route, ils.route);
  EXPECT_EQ(slow.convergence, ils.convergence);
  const SolveResult grown = solve(m, 60, 5, 1, first.route, {{"warm_grow", "5"}});
  const SolveResult filled = solve(m, 60, 5, 1, first.route, {{"warm_grow", "0"}});
  EXPECT_NE(grown.convergence, ils.convergence);
  EXPECT_NE(grown.convergence, filled.convergence);
  for (const SolveResult* r : {&slow, &grown, &filled}) {
    ASSERT_TRUE(validate(m, r->route).ok()) << validate(m, r->route).summary();
    EXPECT_GE(validate(m, r->route).weight, validate(m, first.route).weight - 1e-9);
  }
  EXPECT_THROW(make_iterated_local_search({{"warm_grow", "-1"}}), InputError);
}

TEST(IteratedLocalSearch, CancelledBeforeTheStartStillReturnsAFeasibleRoute) {
  // The set-up and the first local search check the clock: a run whose cancel flag is
  // already set does no iteration and returns the repaired warm start (or the start route).
  const Mission m = thirty_waypoints(4242);
  Route all;
  for (NodeIndex v = 0; v < static_cast<NodeIndex>(m.size()); ++v) all.nodes.push_back(v);
  all.nodes.push_back(m.destination());
  std::atomic<bool> cancel{true};
  for (const bool warm : {true, false}) {
    auto planner = make_iterated_local_search({});
    StopCondition stop;
    stop.with_cancel_flag(&cancel);
    SolveOptions opts;
    if (warm) opts.warm_start = all;
    const SolveResult r = planner->solve(m, stop, opts);
    ASSERT_TRUE(r.found_feasible);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_TRUE(validate(m, r.route).ok()) << validate(m, r.route).summary();
  }
}

TEST(IteratedLocalSearch, AnIterationLimitOfZeroStillSearchesTheStartRoute) {
  // Limits on iterations are judged between iterations: with 0 the planner still returns
  // its start after a full local search; only a cancel flag or the clock interrupts one.
  const Mission m = thirty_waypoints(4545);
  // Warm-started from the bare start -> destination leg, which the search fills.
  Route bare;
  bare.nodes = {m.start(), m.destination()};
  ASSERT_TRUE(validate(m, bare).ok());
  const SolveResult zero = solve(m, 0, 1, 1, bare);
  ASSERT_TRUE(zero.found_feasible);
  EXPECT_EQ(zero.iterations, 0);
  ASSERT_TRUE(validate(m, zero.route).ok());
  EXPECT_GT(zero.route.nodes.size(), 4U);
  EXPECT_GT(validate(m, zero.route).weight, 2.0 * validate(m, bare).weight);
  StopCondition none;
  none.with_max_iterations(0).with_stall_limit(0);
  EXPECT_TRUE(none.should_stop(0));
  EXPECT_FALSE(none.interrupted());
  std::atomic<bool> cancel{true};
  none.with_cancel_flag(&cancel);
  EXPECT_TRUE(none.interrupted());
  StopCondition late;
  late.with_time_limit(0.0);
  EXPECT_TRUE(late.interrupted());
}

TEST(IteratedLocalSearch, SameSeedAndThreadsGiveTheSameRoute) {
  RandomMissionOptions o;
  o.waypoints = 30;
  o.budget_share = 0.25;
  const Mission m = random_mission(42, o);
  for (const int threads : {1, 3}) {
    const SolveResult a = solve(m, 150, 7, threads);
    const SolveResult b = solve(m, 150, 7, threads);
    EXPECT_EQ(a.route, b.route);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.iterations, 150 * threads);
    EXPECT_EQ(a.convergence, b.convergence);
  }
}

TEST(IteratedLocalSearch, ConvergenceIsMinusTheBestWeightAndNeverWorsens) {
  RandomMissionOptions o;
  o.waypoints = 25;
  const Mission m = random_mission(43, o);
  const SolveResult r = solve(m, 100, 1, 2);
  ASSERT_EQ(r.convergence.size(), 100U);
  for (std::size_t k = 1; k < r.convergence.size(); ++k) {
    EXPECT_LE(r.convergence[k], r.convergence[k - 1]);
  }
  EXPECT_NEAR(-r.convergence.back(), validate(m, r.route).weight, 1e-9);
}

TEST(IteratedLocalSearch, NoRouteFitsIsInfeasible) {
  RandomMissionOptions o;
  o.budget_share = 0.001;
  const Mission m = random_mission(44, o);
  const SolveResult r = solve(m, 10);
  EXPECT_FALSE(r.found_feasible);
  EXPECT_EQ(r.status, SolveStatus::Infeasible);
  o.tour = true;
  const SolveResult t = solve(random_mission(45, o), 10);
  EXPECT_FALSE(t.found_feasible);
  EXPECT_EQ(t.status, SolveStatus::Infeasible);
}

TEST(IteratedLocalSearch, NoRouteExistsIsInfeasible) {
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 1000.0;
  for (int i = 0; i < 4; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = 10.0 * i;
    s.waypoints.push_back(w);
  }
  s.edges = {{"w0", "w1", std::nullopt}, {"w2", "w3", std::nullopt}};
  s.start = "w0";
  s.destination = "w3";
  const SolveResult path = solve(Mission(s), 10);
  EXPECT_EQ(path.status, SolveStatus::Infeasible);
  EXPECT_FALSE(path.found_feasible);
  // A closed tour needs a cycle of three legs at least; w0-w1-w0 repeats an edge.
  s.destination = "w0";
  const SolveResult tour = solve(Mission(s), 10);
  EXPECT_EQ(tour.status, SolveStatus::Infeasible);
}

TEST(IteratedLocalSearch, FollowsAPathThroughASparseGraph) {
  // A chain w0 - w1 - ... - w5 and nothing else: the only route is the chain.
  MissionSpec s;
  s.source = "test";
  s.speed = 1.0;
  s.time_available = 1000.0;
  for (int i = 0; i < 6; ++i) {
    WaypointSpec w;
    w.id = fmt::format("w{}", i);
    w.x = 10.0 * i;
    s.waypoints.push_back(w);
    if (i > 0) s.edges.push_back({fmt::format("w{}", i - 1), w.id, std::nullopt});
  }
  s.start = "w0";
  s.destination = "w5";
  const Mission m(std::move(s));
  const SolveResult r = solve(m, 10);
  ASSERT_TRUE(r.found_feasible);
  EXPECT_EQ(r.route.nodes, (std::vector<NodeIndex>{0, 1, 2, 3, 4, 5}));
}

TEST(IteratedLocalSearch, StopsWithoutLimitsAndHonoursATimeLimit) {
  RandomMissionOptions o;
  o.waypoints = 20;
  const Mission m = random_mission(46, o);
  auto planner = make_iterated_local_search({{"stall", "50"}});
  const SolveResult r = planner->solve(m, StopCondition{}, SolveOptions{});
  EXPECT_TRUE(r.found_feasible);
  EXPECT_GE(r.iterations, 50);
  StopCondition stop;
  stop.with_time_limit(0.05);
  const SolveResult timed = make_iterated_local_search({})->solve(m, stop, SolveOptions{});
  EXPECT_TRUE(validate(m, timed.route).ok());
}

TEST(IteratedLocalSearch, RejectsUnknownAndOutOfRangeParameters) {
  EXPECT_THROW(make_iterated_local_search({{"colour", "blue"}}), InputError);
  EXPECT_THROW(make_iterated_local_search({{"pool", "0"}}), InputError);
  EXPECT_THROW(make_iterated_local_search({{"accept", "x"}}), InputError);
  EXPECT_THROW(make_iterated_local_search({{"or_opt", "9"}}), InputError);
  EXPECT_THROW(make_iterated_local_search({{"or_opt", "-2"}}), InputError);
  EXPECT_EQ(search::IlsParams::parse({}).or_opt, -1);  // automatic
  EXPECT_EQ(search::IlsParams::parse({{"or_opt", "0"}}).or_opt, 0);
}

TEST(IteratedLocalSearch, EveryDeclaredParameterReachesItsField) {
  // One non-default value per key, and the field it must land in.
  using Get = std::function<double(const IlsParams&)>;
  const std::map<std::string, std::pair<std::string, Get>> cases = {
      {"neighbours", {"5", [](const IlsParams& p) { return p.neighbours; }}},
      {"reorder_neighbours", {"7", [](const IlsParams& p) { return p.reorder_neighbours; }}},
      {"or_opt", {"1", [](const IlsParams& p) { return p.or_opt; }}},
      {"perturb", {"0.5", [](const IlsParams& p) { return p.search.perturb_fraction; }}},
      {"perturb_max", {"20", [](const IlsParams& p) { return p.search.perturb_max; }}},
      {"rate", {"0", [](const IlsParams& p) { return p.search.exchange_rate; }}},
      {"spatial_ruin", {"1", [](const IlsParams& p) { return p.spatial_ruin; }}},
      {"run_moves", {"0", [](const IlsParams& p) { return p.run_moves; }}},
      {"accept", {"0.05", [](const IlsParams& p) { return p.accept; }}},
      {"pool", {"2", [](const IlsParams& p) { return static_cast<double>(p.pool); }}},
      {"crossover", {"0.6", [](const IlsParams& p) { return p.crossover; }}},
      {"noise", {"0.5", [](const IlsParams& p) { return p.noise; }}},
      {"anchor", {"0.25", [](const IlsParams& p) { return p.anchor; }}},
      {"fresh_noise", {"2", [](const IlsParams& p) { return p.fresh_noise; }}},
      {"warm_grow", {"7", [](const IlsParams& p) { return static_cast<double>(p.warm_grow); }}},
      {"restart", {"30", [](const IlsParams& p) { return static_cast<double>(p.restart); }}},
      {"stall", {"99", [](const IlsParams& p) { return static_cast<double>(p.stall); }}},
      {"default_time", {"2.5", [](const IlsParams& p) { return p.default_time; }}},
      {"rank", {"0", [](const IlsParams& p) { return p.rank; }}},
  };
  std::set<std::string> declared;
  for (const ParamSpec& spec : ils_param_table().specs()) declared.insert(spec.name);
  std::set<std::string> tested;
  for (const auto& [key, value_and_field] : cases) tested.insert(key);
  EXPECT_EQ(declared, tested) << "a declared parameter without a case here, or a stale case";
  const IlsParams defaults;
  for (const auto& [key, value_and_field] : cases) {
    const auto& [value, field] = value_and_field;
    const IlsParams parsed = IlsParams::parse({{key, value}});
    EXPECT_DOUBLE_EQ(field(parsed), std::stod(value)) << key;
    EXPECT_NE(field(defaults), std::stod(value)) << key << ": the case must change the default";
  }
}

TEST(IteratedLocalSearch, SearchParametersChangeTheSearch) {
  // A parameter parsed and then ignored would give the default run's route and convergence
  // (same seed, same iterations).
  RandomMissionOptions o;
  o.waypoints = 30;
  o.budget_share = 0.3;
  o.node_tasks = true;
  const Mission m = random_mission(9191, o);
  // Edge profits here: spatial ruin and fresh routes are off by default, so `anchor` and
  // `restart`'s fresh route are compared against runs with fresh routes on.
  const PlannerParams none;
  const PlannerParams fresh = {{"fresh_noise", "1"}};
  const std::vector<std::pair<PlannerParams, PlannerParams>> changed = {
      {none, {{"neighbours", "4"}}},
      {none, {{"reorder_neighbours", "3"}}},
      {none, {{"or_opt", "1"}}},
      {none, {{"perturb", "0.8"}}},
      {none, {{"perturb_max", "2"}}},
      {none, {{"rate", "0"}}},
      {none, {{"spatial_ruin", "1"}}},
      {none, {{"run_moves", "0"}}},
      {none, {{"accept", "0"}}},
      {none, {{"pool", "2"}}},
      {none, {{"crossover", "0"}}},
      {none, {{"noise", "3"}}},
      {none, {{"fresh_noise", "1"}}},
      {none, {{"rank", "0"}}},
      {fresh, {{"fresh_noise", "1"}, {"anchor", "0"}}},
      {fresh, {{"fresh_noise", "1"}, {"restart", "5"}}},
  };
  for (const auto& [base, params] : changed) {
    const SolveResult plain = solve(m, 200, 3, 1, std::nullopt, base);
    const SolveResult r = solve(m, 200, 3, 1, std::nullopt, params);
    std::string key;
    for (const auto& [k, v] : params) key += k + "=" + v + " ";
    ASSERT_TRUE(validate(m, r.route).ok()) << key;
    EXPECT_TRUE(r.route != plain.route || r.convergence != plain.convergence)
        << key << " ran the search it replaces";
  }
}

TEST(IteratedLocalSearch, PoolBoundsTheEliteRoutes) {
  const Mission m = thirty_waypoints(5151);
  for (const int pool : {1, 2, 8}) {
    IteratedLocalSearch ils(IlsParams::parse({{"pool", std::to_string(pool)}}));
    StopCondition stop;
    stop.with_max_iterations(100);
    SolveOptions options;
    options.threads = 2;
    std::vector<Route> elite;
    ils.solve(m, stop, options, &elite);
    // Each of the two threads keeps at most `pool` routes, and fills its pool in 100
    // iterations on a mission with this many different routes.
    EXPECT_EQ(elite.size(), static_cast<std::size_t>(2 * pool)) << "pool " << pool;
  }
}

TEST(IteratedLocalSearch, DefaultTimeEndsARunGivenNoLimit) {
  // With a stall limit that never ends the run, default_time does.
  const Mission m = thirty_waypoints(6161);
  auto planner = make_iterated_local_search({{"stall", "1000000000"}, {"default_time", "0.05"}});
  const SolveResult r = planner->solve(m, StopCondition{}, SolveOptions{});
  EXPECT_TRUE(r.found_feasible);
  EXPECT_GE(r.seconds, 0.05);
  EXPECT_LT(r.seconds, 2.0);
}

TEST(IteratedLocalSearch, NeighbourListsStillGiveValidRoutes) {
  RandomMissionOptions o;
  o.waypoints = 40;
  o.budget_share = 0.3;
  for (const bool tour : {false, true}) {
    o.tour = tour;
    const Mission m = random_mission(47, o);
    auto planner = make_iterated_local_search(
        {{"neighbours", "5"}, {"reorder_neighbours", "4"}, {"pool", "2"}});
    StopCondition stop;
    stop.with_max_iterations(50);
    const SolveResult r = planner->solve(m, stop, SolveOptions{});
    ASSERT_TRUE(r.found_feasible);
    EXPECT_TRUE(validate(m, r.route).ok()) << validate(m, r.route).summary();
  }
}

}  // namespace
}  // namespace auvplan::search
