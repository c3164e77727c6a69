// GA and PSO behaviour: feasibility, determinism, convergence records, stopping, parameters,
// and the GA reaching the brute-force optimum on a tiny instance.

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/paper/ga_planner.hpp"
#include "auvplan/planners/paper/pso_planner.hpp"
#include "auvplan/planners/registry.hpp"
#include "planners/paper/test_missions.hpp"

namespace auvplan {
namespace {

using testing::random_spec;
using testing::RandomMissionOptions;

SolveResult run(const std::string& planner, const Mission& m, std::uint64_t seed,
                std::int64_t iterations = 60, const PlannerParams& params = {}) {
  auto p = make_planner(planner, params);
  StopCondition stop;
  if (iterations >= 0) stop.with_max_iterations(iterations);
  SolveOptions options;
  options.seed = seed;
  return p->solve(m, stop, options);
}

class PaperPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperPlanners, FeasibleRoutesPassTheValidator) {
  int feasible = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    RandomMissionOptions o;
    o.nodes = 20;
    o.edges = seed % 2 == 0 ? 150 : 50;
    o.closed = seed % 3 == 0;
    o.node_tasks = seed % 4 == 0;
    o.transit_share = seed % 5 == 0 ? 0.25 : 0.0;
    const Mission m(random_spec(seed, o));
    const SolveResult r = run(GetParam(), m, seed, 40);
    EXPECT_EQ(r.planner, GetParam());
    ASSERT_TRUE(r.best_cost_route.has_value());
    if (r.found_feasible) {
      ++feasible;
      EXPECT_EQ(r.status, SolveStatus::Feasible);
      const ValidationReport report = validate(m, r.route);
      EXPECT_TRUE(report.ok()) << "seed " << seed << ": " << report.summary();
      // The best-cost route is never worse than the feasible one by cost.
      EXPECT_LE(evaluate(m, *r.best_cost_route).cost, evaluate(m, r.route).cost + 1e-12);
    } else {
      EXPECT_EQ(r.status, SolveStatus::NoFeasible);
      EXPECT_EQ(r.route, *r.best_cost_route);
    }
  }
  EXPECT_GE(feasible, 8);
}

TEST_P(PaperPlanners, SameSeedSameRouteDifferentSeedsExplore) {
  RandomMissionOptions o;
  o.nodes = 30;
  o.edges = 300;
  const Mission m(random_spec(77, o));
  const SolveResult a = run(GetParam(), m, 5);
  const SolveResult b = run(GetParam(), m, 5);
  EXPECT_EQ(a.route, b.route);
  EXPECT_EQ(a.best_cost_route, b.best_cost_route);
  EXPECT_EQ(a.convergence, b.convergence);
  EXPECT_EQ(a.iterations, b.iterations);
  bool some_differ = false;
  for (std::uint64_t seed = 6; seed <= 10 && !some_differ; ++seed) {
    some_differ = run(GetParam(), m, seed).convergence != a.convergence;
  }
  EXPECT_TRUE(some_differ);
}

TEST_P(PaperPlanners, ConvergenceIsTheBestCostSoFar) {
  RandomMissionOptions o;
  o.nodes = 25;
  o.edges = 200;
  const Mission m(random_spec(3, o));
  const SolveResult r = run(GetParam(), m, 11, 50);
  ASSERT_EQ(r.convergence.size(), static_cast<std::size_t>(r.iterations) + 1);
  for (std::size_t k = 1; k < r.convergence.size(); ++k) {
    EXPECT_LE(r.convergence[k], r.convergence[k - 1]) << "iteration " << k;
  }
  EXPECT_NEAR(r.convergence.back(), evaluate(m, *r.best_cost_route).cost, 1e-9);
  EXPECT_GT(r.seconds, 0.0);
}

TEST_P(PaperPlanners, StopConditionIterationsOverrideTheDefault) {
  RandomMissionOptions o;
  o.nodes = 15;
  o.edges = 60;
  const Mission m(random_spec(4, o));
  EXPECT_EQ(run(GetParam(), m, 1, 7, {{"stall", "0"}}).iterations, 7);
  // No limit from the stop condition: the planner's own default (here set to 13).
  EXPECT_EQ(run(GetParam(), m, 1, -1, {{"iterations", "13"}, {"stall", "0"}}).iterations, 13);
  EXPECT_EQ(run(GetParam(), m, 1, -1, {{"stall", "0"}}).iterations, 250);
}

TEST_P(PaperPlanners, StallStopsARunThatNoLongerImproves) {
  RandomMissionOptions o;
  o.nodes = 8;
  o.edges = 14;
  const Mission m(random_spec(9, o));
  const SolveResult r = run(GetParam(), m, 2, 1000, {{"stall", "5"}});
  ASSERT_LT(r.iterations, 1000);
  ASSERT_GE(r.convergence.size(), 6U);
  const auto n = r.convergence.size();
  for (std::size_t k = n - 5; k < n; ++k) EXPECT_EQ(r.convergence[k], r.convergence[n - 6]);
}

TEST_P(PaperPlanners, UnboundedRunIsRejected) {
  const Mission m(random_spec(1));
  EXPECT_THROW(run(GetParam(), m, 1, -1, {{"iterations", "0"}, {"stall", "0"}}), InputError);
}

TEST_P(PaperPlanners, NoFeasibleRouteIsReportedPlainly) {
  RandomMissionOptions o;
  o.time_available = 10.0;  // no leg of the 10 km box fits in 10 s
  const Mission m(random_spec(8, o));
  const SolveResult r = run(GetParam(), m, 1, 20);
  EXPECT_FALSE(r.found_feasible);
  EXPECT_EQ(r.status, SolveStatus::NoFeasible);
  ASSERT_TRUE(r.best_cost_route.has_value());
  EXPECT_EQ(r.route, *r.best_cost_route);
  EXPECT_FALSE(validate(m, r.route).ok());
  EXPECT_TRUE(validate(m, r.route).violates(Criterion::OverTime));
}

TEST_P(PaperPlanners, WarmStartIsNeverLost) {
  RandomMissionOptions o;
  o.nodes = 20;
  o.edges = 120;
  const Mission m(random_spec(21, o));
  // A feasible route from one run warm-starts a very short run of another seed.
  const SolveResult first = run(GetParam(), m, 1, 60);
  ASSERT_TRUE(first.found_feasible);
  auto p = make_planner(GetParam(), {});
  StopCondition stop;
  stop.with_max_iterations(1);
  SolveOptions options;
  options.seed = 99;
  options.warm_start = first.route;
  const SolveResult second = p->solve(m, stop, options);
  ASSERT_TRUE(second.found_feasible);
  EXPECT_LE(evaluate(m, second.route).cost, evaluate(m, first.route).cost + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(GaAndPso, PaperPlanners, ::testing::Values("ga", "pso"));

// Every simple start->destination path (every simple cycle through the start for a closed
// tour), by depth-first search.
void enumerate_paths(const Mission& m, std::vector<NodeIndex>& path, std::vector<bool>& seen,
                     const std::function<void(const std::vector<NodeIndex>&)>& visit) {
  const NodeIndex u = path.back();
  if (m.closed_tour()) {
    if (path.size() >= 3 && m.has_edge(u, m.start())) {
      path.push_back(m.start());
      visit(path);
      path.pop_back();
    }
  } else if (u == m.destination()) {
    visit(path);
    return;
  }
  for (const NodeIndex v : m.neighbours(u)) {
    if (seen[static_cast<std::size_t>(v)]) continue;
    seen[static_cast<std::size_t>(v)] = true;
    path.push_back(v);
    enumerate_paths(m, path, seen, visit);
    path.pop_back();
    seen[static_cast<std::size_t>(v)] = false;
  }
}

TEST(GaPlanner, FindsTheBruteForceOptimumOnTinyInstances) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    RandomMissionOptions o;
    o.closed = seed > 4;
    o.nodes = 8;
    o.edges = 16;
    o.box = 4000.0;
    o.time_available = 5000.0;
    const Mission m(random_spec(seed, o));
    double best = kInfinity;
    int feasible_paths = 0;
    std::vector<NodeIndex> path{m.start()};
    std::vector<bool> seen(m.size(), false);
    seen[static_cast<std::size_t>(m.start())] = true;
    enumerate_paths(m, path, seen, [&](const std::vector<NodeIndex>& p) {
      const RouteMetrics metrics = evaluate(m, Route{p, {}});
      if (metrics.feasible) {
        ++feasible_paths;
        best = std::min(best, metrics.cost);
      }
    });
    ASSERT_GT(feasible_paths, 1) << "seed " << seed;
    const SolveResult r = run("ga", m, seed, 150);
    ASSERT_TRUE(r.found_feasible) << "seed " << seed;
    EXPECT_NEAR(evaluate(m, r.route).cost, best, 1e-12)
        << "seed " << seed << " (" << feasible_paths << " feasible paths)";
    // The plain GA (no immigrants) may stall above it on a sparse graph, never below.
    const SolveResult plain = run("ga", m, seed, 150, {{"immigrants", "0"}});
    ASSERT_TRUE(plain.found_feasible) << "seed " << seed;
    EXPECT_GE(evaluate(m, plain.route).cost, best - 1e-12);
  }
}

TEST(PaperParams, DefaultsMatchTheDocumentation) {
  const GaParams ga = parse_ga_params({});
  EXPECT_EQ(ga.population, 100);
  EXPECT_DOUBLE_EQ(ga.immigrants, 0.3);
  EXPECT_EQ(ga.stall, 100);
  EXPECT_EQ(ga.iterations, 250);
  EXPECT_DOUBLE_EQ(ga.mix, 0.5);
  EXPECT_EQ(ga.elite, 2);
  const PsoParams pso = parse_pso_params({});
  EXPECT_EQ(pso.particles, 100);
  EXPECT_EQ(pso.stall, 0);
  EXPECT_EQ(pso.iterations, 250);
  EXPECT_DOUBLE_EQ(pso.position_bound, 100.0);
  EXPECT_DOUBLE_EQ(pso.init_velocity, 20.0);
}

TEST(PaperParams, ParsesTypedValues) {
  const GaParams ga = parse_ga_params({{"population", "80"}, {"mix", "0.25"}, {"elite", "79"}});
  EXPECT_EQ(ga.population, 80);
  EXPECT_DOUBLE_EQ(ga.mix, 0.25);
  EXPECT_EQ(ga.elite, 79);
  const PsoParams pso = parse_pso_params({{"w", "0.9"}, {"c1", "2"}, {"c2", "1.5"}});
  EXPECT_DOUBLE_EQ(pso.w, 0.9);
  EXPECT_DOUBLE_EQ(pso.c1, 2.0);
  EXPECT_DOUBLE_EQ(pso.c2, 1.5);
}

TEST(PaperParams, RejectsUnknownKeysAndBadValues) {
  EXPECT_THROW(parse_ga_params({{"populaton", "50"}}), InputError);
  EXPECT_THROW(parse_ga_params({{"mix", "1.5"}}), InputError);
  EXPECT_THROW(parse_ga_params({{"population", "1"}}), InputError);
  EXPECT_THROW(parse_ga_params({{"population", "10"}, {"elite", "10"}}), InputError);
  EXPECT_THROW(parse_ga_params({{"crossover_rate", "lots"}}), InputError);
  EXPECT_THROW(parse_pso_params({{"inertia", "0.7"}}), InputError);
  EXPECT_THROW(parse_pso_params({{"w", "-0.1"}}), InputError);
  EXPECT_THROW(parse_pso_params({{"c2", "5"}}), InputError);
  EXPECT_THROW(parse_pso_params({{"particles", "2.5"}}), InputError);
  // The registry passes parameters through the same parser.
  EXPECT_THROW(make_planner("pso", {{"bogus", "1"}}), InputError);
  EXPECT_NO_THROW(make_ga_planner({{"stall", "0"}}));
}

}  // namespace
}  // namespace auvplan
