#include "auvplan/scenario/experiments.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "auvplan/model/errors.hpp"
#include "auvplan/scenario/generator.hpp"
#include "auvplan/scenario/report.hpp"

namespace auvplan {
namespace {

TEST(Summarise, OddSample) {
  const std::vector<double> v{3.0, 1.0, 2.0};
  const Summary s = summarise(v);
  EXPECT_EQ(s.count, 3U);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 3.0);
}

TEST(Summarise, EvenSampleTakesTheMeanOfTheMiddleTwo) {
  const std::vector<double> v{10.0, 1.0, 3.0, 2.0};
  const Summary s = summarise(v);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  // deviations -3, -2, -1, 6: squares 50, over n - 1 = 3
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(50.0 / 3.0));
}

TEST(Summarise, EmptyAndSingle) {
  const Summary e = summarise(std::vector<double>{});
  EXPECT_EQ(e.count, 0U);
  EXPECT_TRUE(std::isnan(e.median));
  EXPECT_TRUE(std::isnan(e.sd));
  const Summary one = summarise(std::vector<double>{7.5});
  EXPECT_DOUBLE_EQ(one.median, 7.5);
  EXPECT_DOUBLE_EQ(one.sd, 0.0);
}

RunRecord record(const std::string& scenario, std::uint64_t scenario_seed,
                 const std::string& planner, double weight, bool feasible, double seconds) {
  RunRecord r;
  r.scenario = scenario;
  r.scenario_seed = scenario_seed;
  r.planner = planner;
  r.seconds = seconds;
  r.metrics.weight = weight;
  r.metrics.feasible = feasible;
  r.metrics.travel_time = feasible ? 25000.0 : 26000.0;
  r.metrics.violation = feasible ? 0.0 : 1.0 - 25200.0 / 26000.0;
  r.metrics.tasks = static_cast<int>(weight / 2.0);
  r.valid = feasible;
  r.found_feasible = feasible;
  r.status = feasible ? SolveStatus::Feasible : SolveStatus::NoFeasible;
  r.best_cost = r.metrics;
  return r;
}

TEST(Aggregate, GroupsInOrderWithRatesMediansAndGaps) {
  std::vector<RunRecord> runs{
      record("G1", 1, "ga", 40.0, true, 1.0),  record("G1", 1, "ga", 50.0, true, 3.0),
      record("G1", 1, "ga", 10.0, false, 2.0), record("G1", 1, "pso", 30.0, true, 4.0),
      record("G2", 1, "ga", 60.0, true, 5.0),  record("G1", 1, "exact", 80.0, true, 9.0),
  };
  runs[5].status = SolveStatus::Optimal;
  // The paper's rule picked an infeasible route in one GA run.
  runs[1].best_cost.feasible = false;
  runs[1].best_cost.violation = 0.01;

  const std::vector<Aggregate> ag = aggregate_runs(runs);
  ASSERT_EQ(ag.size(), 4U);
  EXPECT_EQ(ag[0].scenario, "G1");
  EXPECT_EQ(ag[0].planner, "ga");
  EXPECT_EQ(ag[1].planner, "pso");
  EXPECT_EQ(ag[2].scenario, "G2");
  EXPECT_EQ(ag[3].planner, "exact");

  const Aggregate& ga = ag[0];
  EXPECT_EQ(ga.runs, 3U);
  EXPECT_DOUBLE_EQ(ga.seconds.median, 2.0);
  EXPECT_DOUBLE_EQ(ga.weight.median, 40.0);
  EXPECT_DOUBLE_EQ(ga.feasible_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(ga.valid_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(ga.best_cost_feasible_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(ga.best_cost_violation.max, 1.0 - 25200.0 / 26000.0);
  // Reference on G1 is exact's 80, proven: gaps 50% and 37.5%, the infeasible run left out.
  EXPECT_EQ(ga.gap.count, 2U);
  EXPECT_DOUBLE_EQ(ga.gap.min, 37.5);
  EXPECT_DOUBLE_EQ(ga.gap.max, 50.0);
  EXPECT_TRUE(ga.reference_optimal);
  EXPECT_EQ(ga.reached_reference, 0U);
  EXPECT_EQ(ag[3].reached_reference, 1U);
  EXPECT_EQ(ag[2].reached_reference, 1U);
  EXPECT_DOUBLE_EQ(ag[1].gap.median, 62.5);
  // G2: the only run is its own reference, nothing proven.
  EXPECT_DOUBLE_EQ(ag[2].gap.median, 0.0);
  EXPECT_FALSE(ag[2].reference_optimal);
  EXPECT_DOUBLE_EQ(ag[3].gap.median, 0.0);
}

TEST(Aggregate, GapReferenceIsPerMissionInMonteCarlo) {
  // Two topologies (scenario seeds 11 and 12) of the same scenario.
  const std::vector<RunRecord> runs{
      record("mc", 11, "ga", 40.0, true, 1.0),
      record("mc", 11, "pso", 20.0, true, 1.0),
      record("mc", 12, "ga", 10.0, true, 1.0),
      record("mc", 12, "pso", 10.0, true, 1.0),
  };
  const auto ag = aggregate_runs(runs);
  ASSERT_EQ(ag.size(), 2U);
  EXPECT_DOUBLE_EQ(ag[0].gap.max, 0.0);   // GA is the reference on both
  EXPECT_DOUBLE_EQ(ag[1].gap.max, 50.0);  // PSO: 20 of 40, then 10 of 10
  EXPECT_DOUBLE_EQ(ag[1].gap.min, 0.0);
}

TEST(Csv, OneLinePerRunAndQuoting) {
  std::vector<RunRecord> runs{record("G1", 1, "ga", 40.0, true, 1.5),
                              record("G1", 1, "pso", 30.0, true, 2.5)};
  runs[0].route = "1 5 50";
  runs[1].validation = "over time, by 10 s";
  const std::string csv = runs_csv(runs);
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].rfind("scenario,scenario_seed,planner,run,seed,status,seconds", 0), 0U);
  EXPECT_EQ(lines[1].rfind("G1,1,ga,0,0,feasible,1.5,", 0), 0U) << lines[1];
  EXPECT_NE(lines[1].find(",1 5 50,"), std::string::npos);
  EXPECT_NE(lines[2].find("\"over time, by 10 s\""), std::string::npos);

  const std::string summary = aggregates_csv(aggregate_runs(runs));
  std::istringstream sin(summary);
  std::vector<std::string> slines;
  while (std::getline(sin, line)) slines.push_back(line);
  ASSERT_EQ(slines.size(), 3U);
  EXPECT_EQ(slines[1].rfind("G1,ga,1,1.5,0,1.5,1.5,1.5,", 0), 0U) << slines[1];
}

TEST(PaperTable, HoldsTheFourColumnsAsPrinted) {
  ASSERT_EQ(paper_table2().size(), 4U);
  const auto* ga1 = paper_table2_column("G1", "ga");
  ASSERT_NE(ga1, nullptr);
  EXPECT_DOUBLE_EQ(ga1->cpu_seconds, 4.5);
  EXPECT_EQ(ga1->tasks, 19);
  const auto* pso2 = paper_table2_column("G2", "pso");
  ASSERT_NE(pso2, nullptr);
  EXPECT_DOUBLE_EQ(pso2->violation, 0.0043);
  EXPECT_EQ(paper_table2_column("G1", "auto"), nullptr);
}

TEST(Planners, UnknownNameIsAnErrorNotUnavailable) {
  EXPECT_THROW(check_planners({PlannerSetup{.name = "no-such-planner"}}), InputError);
}

TEST(MonteCarlo, TopologySeedsDifferPerRunAndAreStable) {
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < 100; ++k) seeds.insert(montecarlo_topology_seed(1, k));
  EXPECT_EQ(seeds.size(), 100U);
  EXPECT_EQ(montecarlo_topology_seed(1, 7), montecarlo_topology_seed(1, 7));
  EXPECT_NE(montecarlo_topology_seed(1, 7), montecarlo_topology_seed(2, 7));
  EXPECT_LT(montecarlo_topology_seed(5, 3), std::uint64_t{1} << 53U);
}

TEST(MonteCarlo, RejectsBadCounts) {
  MonteCarloConfig c;
  c.runs = 0;
  EXPECT_THROW(run_montecarlo(c), InputError);
  c.runs = 1;
  c.threads = 0;
  EXPECT_THROW(run_montecarlo(c), InputError);
  Table2Config t;
  t.seeds = 0;
  EXPECT_THROW(run_table2(t), InputError);
}

// Every available planner on small Monte Carlo topologies: every route the validator's,
// and the same numbers with one thread or two.
TEST(MonteCarlo, DeterministicAcrossThreadCountsAndValidated) {
  MonteCarloConfig c;
  c.runs = 3;
  c.scenario.waypoints = 12;
  c.scenario.edges = 50;
  c.planners = {PlannerSetup{.name = "pso", .iterations = 15},
                PlannerSetup{.name = "ga", .iterations = 15}};
  const ExperimentResult one = run_montecarlo(c);
  c.threads = 2;
  std::size_t progress_calls = 0;
  const ExperimentResult two =
      run_montecarlo(c, [&](std::size_t, std::size_t, const RunRecord&) { ++progress_calls; });
  ASSERT_EQ(one.runs.size(), two.runs.size());
  EXPECT_EQ(progress_calls, two.runs.size());
  std::size_t available = 0;
  for (const auto& p : one.planners) available += p.available ? 1 : 0;
  EXPECT_EQ(one.runs.size(), 3 * available);
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    const RunRecord& a = one.runs[i];
    const RunRecord& b = two.runs[i];
    EXPECT_EQ(a.planner, b.planner);
    EXPECT_EQ(a.scenario_seed, b.scenario_seed);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.route, b.route);
    EXPECT_EQ(a.metrics.weight, b.metrics.weight);
    EXPECT_EQ(a.run, i / available);
    if (a.found_feasible) {
      EXPECT_TRUE(a.valid) << a.planner << " run " << a.run << ": " << a.validation;
    }
  }
}

// A setup's own thread count reaches its planner: auto with 10 iterations a thread runs 10
// iterations with one thread and 20 with two (experiments' --auto-threads).
TEST(RunPlannerOnce, ThePlannersThreadsAreTheSetups) {
  ScenarioSpec spec = scenario_preset("montecarlo");
  spec.waypoints = 12;
  spec.edges = 50;
  const Mission m(generate_scenario(spec));
  PlannerSetup one{.name = "auto", .iterations = 10};
  PlannerSetup two = one;
  two.threads = 2;
  const RunRecord a = run_planner_once(m, one, 3, CostParams{});
  const RunRecord b = run_planner_once(m, two, 3, CostParams{});
  EXPECT_EQ(a.iterations, 10);
  EXPECT_EQ(b.iterations, 20);
  EXPECT_TRUE(a.valid) << a.validation;
  EXPECT_TRUE(b.valid) << b.validation;
}

TEST(Convergence, CurvesNeverRiseAndFillTheCsv) {
  ConvergenceConfig c;
  c.scenario = "montecarlo";
  for (auto& p : c.planners) p.iterations = 20;
  const ConvergenceResult r = run_convergence(c);
  EXPECT_EQ(r.scenario.waypoints, 20);
  std::size_t longest = 0;
  for (const auto& run : r.runs) {
    ASSERT_FALSE(run.convergence.empty()) << run.planner;
    EXPECT_LE(run.convergence.size(), 21U) << run.planner;  // the start, then one per iteration
    for (std::size_t i = 1; i < run.convergence.size(); ++i) {
      EXPECT_LE(run.convergence[i], run.convergence[i - 1]) << run.planner << " at " << i;
    }
    longest = std::max(longest, run.convergence.size());
    if (run.found_feasible) {
      EXPECT_TRUE(run.valid) << run.validation;
    }
  }
  const std::string csv = convergence_csv(r);
  std::size_t lines = 0;
  for (char ch : csv) lines += ch == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 1 + longest);
  if (r.runs.size() == 2) {
    EXPECT_EQ(csv.rfind("iteration,pso,ga\n0,", 0), 0U) << csv.substr(0, 40);
  }
}

TEST(Table2, RunsEverySeedOnOneFixedGraphPerScenario) {
  Table2Config c;
  c.scenarios = {"G1"};
  c.seeds = 2;
  c.base_seed = 5;
  c.threads = 2;
  c.planners = {PlannerSetup{.name = "pso", .iterations = 5},
                PlannerSetup{.name = "ga", .iterations = 5}};
  const ExperimentResult r = run_table2(c);
  ASSERT_EQ(r.scenarios.size(), 1U);
  EXPECT_EQ(r.scenarios[0].edges, 1197);
  std::size_t available = 0;
  for (const auto& p : r.planners) available += p.available ? 1 : 0;
  ASSERT_EQ(r.runs.size(), 2 * available);
  EXPECT_EQ(r.aggregates.size(), available);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(r.runs[i].scenario, "G1");
    EXPECT_EQ(r.runs[i].scenario_seed, 1U);
    EXPECT_EQ(r.runs[i].seed, 5 + i % 2);  // seeds base, base + 1 for every planner
    if (r.runs[i].found_feasible) {
      EXPECT_TRUE(r.runs[i].valid) << r.runs[i].validation;
    }
  }
}

TEST(Table2, VaryGraphGivesEachSeedItsOwnGraph) {
  Table2Config c;
  c.scenarios = {"G1"};
  c.seeds = 3;
  c.scenario_seed = 10;
  c.vary_graph = true;
  PlannerSetup once{.name = "ga", .iterations = 3};
  once.once_per_scenario = true;
  c.planners = {PlannerSetup{.name = "pso", .iterations = 3}, once};
  const ExperimentResult r = run_table2(c);
  for (const auto& run : r.runs) {
    EXPECT_EQ(run.scenario_seed, 10 + run.run) << run.planner;  // once per graph, too
    EXPECT_EQ(run.seed, 1 + run.run);
  }
  std::size_t available = 0;
  for (const auto& p : r.planners) available += p.available ? 1 : 0;
  EXPECT_EQ(r.runs.size(), 3 * available);
}

TEST(TextTable, AlignsColumns) {
  TextTable t({"metric", "GA", "PSO"});
  t.add_row({"weight", "52.10", "8.00"});
  t.add_rule();
  t.add_row({"tasks", "19"});
  EXPECT_EQ(t.render(""),
            "metric     GA   PSO\n"
            "-------------------\n"
            "weight  52.10  8.00\n"
            "-------------------\n"
            "tasks      19\n");
}

}  // namespace
}  // namespace auvplan
