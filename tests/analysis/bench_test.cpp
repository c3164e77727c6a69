// The benchmark runner on a tiny temporary folder with fake planners whose results are
// known: a brute-force planner (the optimum), a direct one (nothing collected), liars.

#include "auvplan/analysis/bench.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "auvplan/eval/validator.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

// The best validated route by exhaustive search (missions of a handful of waypoints).
Route brute_force(const Mission& m) {
  Route best;
  double best_weight = -1.0;
  std::vector<NodeIndex> path = {m.start()};
  std::vector<bool> used(m.size(), false);
  used[static_cast<std::size_t>(m.start())] = true;
  auto dfs = [&](auto&& self) -> void {
    Route candidate{path, {}};
    candidate.nodes.push_back(m.destination());
    const ValidationReport r = validate(m, candidate);
    if (r.ok() && r.weight > best_weight) {
      best_weight = r.weight;
      best = candidate;
    }
    for (const NodeIndex v : m.neighbours(path.back())) {
      if (used[static_cast<std::size_t>(v)] || v == m.destination()) continue;
      used[static_cast<std::size_t>(v)] = true;
      path.push_back(v);
      self(self);
      path.pop_back();
      used[static_cast<std::size_t>(v)] = false;
    }
  };
  dfs(dfs);
  return best;
}

enum class Mode { Best, Direct, BestOnOddSeeds, LieOverTime, NoRoute, ProveOptimal, LowBound };

struct Seen {
  std::vector<std::uint64_t> seeds;
  std::set<int> threads;
  double time_limit = 0.0;
  std::int64_t max_iterations = 0;
  int stops_at_reference = 0;
};

class FakePlanner : public Planner {
 public:
  FakePlanner(Mode mode, Seen* seen) : mode_(mode), seen_(seen) {}
  std::string_view name() const noexcept override { return "fake"; }

  SolveResult solve(const Mission& m, const StopCondition& stop,
                    const SolveOptions& options) override {
    if (seen_ != nullptr) {
      seen_->seeds.push_back(options.seed);
      seen_->threads.insert(options.threads);
      seen_->time_limit = stop.time_limit();
      seen_->max_iterations = stop.max_iterations();
    }
    SolveResult r;
    r.planner = "fake";
    r.found_feasible = true;
    r.status = SolveStatus::Feasible;
    Mode mode = mode_;
    if (mode == Mode::BestOnOddSeeds) mode = options.seed % 2 == 1 ? Mode::Best : Mode::Direct;
    switch (mode) {
      case Mode::Best:
      case Mode::ProveOptimal:
      case Mode::BestOnOddSeeds:
        r.route = brute_force(m);
        if (mode == Mode::ProveOptimal) r.status = SolveStatus::Optimal;
        if (seen_ != nullptr && stop.should_stop(0, 0, validate(m, r.route).weight)) {
          ++seen_->stops_at_reference;
        }
        break;
      case Mode::Direct:
        r.route.nodes = {m.start(), m.destination()};
        break;
      case Mode::LieOverTime: {
        // Every waypoint in index order: far over any budget of the test instances.
        r.route.nodes.push_back(m.start());
        for (NodeIndex v = 0; v < static_cast<NodeIndex>(m.size()); ++v) {
          if (v != m.start() && v != m.destination()) r.route.nodes.push_back(v);
        }
        r.route.nodes.push_back(m.destination());
        break;
      }
      case Mode::LowBound:
        r.route = brute_force(m);
        r.bound = validate(m, r.route).weight + 0.5;
        break;
      case Mode::NoRoute:
        r.found_feasible = false;
        r.status = SolveStatus::NoFeasible;
        break;
    }
    return r;
  }

 private:
  Mode mode_;
  Seen* seen_;
};

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

class BenchRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("auvplan_bench_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    // Path instances, start (0,0) end (10,0); optimum by hand:
    // Tmax 12: 1-4-2 = 2 * sqrt(34) = 11.66 collects 6 (1-3-4-2 = 13.83 is too long);
    // Tmax 14: 1-3-4-2 = 5 + 3 + 5.83 = 13.83 collects 4 + 6 = 10; node 5 never fits.
    const std::string nodes = "0 0 0\n10 0 0\n5 0 4\n5 3 6\n0 5 10\n";
    write(root_ / "paths" / "t12.txt", "12 1\n" + nodes);
    write(root_ / "paths" / "t14.txt", "14 1\n" + nodes);
    // Closed tour, limit 22: 1-2-3-1 = 5 + 5 + 10 = 20 collects 30; with 4 it is 25.
    write(root_ / "tours" / "tiny.oplib",
          "NAME : tiny\nTYPE : OP\nDIMENSION : 4\nCOST_LIMIT : 22\nEDGE_WEIGHT_TYPE : EUC_2D\n"
          "NODE_COORD_SECTION\n1 0 0\n2 3 4\n3 6 8\n4 0 8.6\nNODE_SCORE_SECTION\n1 0\n2 10\n"
          "3 20\n4 5\nDEPOT_SECTION\n1\n-1\nEOF\n");
    // Edge tasks: s-a-d = 5 + 5 <= 12 collects 4/2 + 6/1 = 8.
    write(root_ / "mission" / "small.json", R"({"format": "auvplan-mission/1", "name": "small",
      "vehicle": {"speed": 1}, "time_available": 12, "start": "s", "destination": "d",
      "waypoints": [{"id": "s", "x": 0, "y": 0}, {"id": "a", "x": 3, "y": 4},
                    {"id": "b", "x": 3, "y": -9}, {"id": "d", "x": 6, "y": 0}],
      "edges": [{"from": "s", "to": "a", "task": {"priority": 4, "risk": 2}},
                {"from": "a", "to": "d", "task": {"priority": 6, "risk": 1}},
                {"from": "s", "to": "b"}, {"from": "b", "to": "d"}, {"from": "s", "to": "d"}]})");
    write(root_ / "mission" / "small.route.json", "{}");  // not an instance
    write(root_ / "README.md", "notes\n");
    write(root_ / "paths" / ".hidden.txt", "garbage\n");
    write(root_ / "paths" / "README.txt", "garbage\n");
    write(root_ / "reference.csv",
          "instance,n,reference,status\npaths/t12.txt,5,6,optimal\npaths/t14.txt,5,10,optimal\n"
          "tours/tiny.oplib,4,30,optimal\n");
  }
  void TearDown() override { fs::remove_all(root_); }

  BenchOptions options(Mode mode, Seen* seen = nullptr) const {
    BenchOptions o;
    o.folder = root_.string();
    o.reference_csvs = {(root_ / "reference.csv").string()};
    o.seeds = 2;
    o.planner_factory = [mode, seen] { return std::make_unique<FakePlanner>(mode, seen); };
    return o;
  }

  const InstanceSummary& instance(const BenchReport& r, const std::string& name) const {
    for (const auto& s : r.instances) {
      if (s.instance == name) return s;
    }
    throw std::runtime_error("no instance " + name);
  }

  fs::path root_;
};

TEST_F(BenchRunner, DiscoversInstancesRecursivelyAndSorted) {
  const std::vector<std::string> expected = {"mission/small.json", "paths/t12.txt", "paths/t14.txt",
                                             "tours/tiny.oplib"};
  EXPECT_EQ(discover_instances(root_.string()), expected);
  EXPECT_EQ(discover_instances((root_ / "paths" / "t12.txt").string()),
            std::vector<std::string>{"t12.txt"});
  EXPECT_THROW(discover_instances((root_ / "nope").string()), IoError);
}

TEST_F(BenchRunner, BruteForceHitsEveryReference) {
  Seen seen;
  BenchOptions o = options(Mode::Best, &seen);
  o.threads = 3;
  o.first_seed = 7;
  o.time_limit = 1000.0;  // generous: the time-to-target check below must not see the limit
  const BenchReport r = run_benchmark(o);
  EXPECT_EQ(r.planner, "fake");
  ASSERT_EQ(r.instances.size(), 4u);
  ASSERT_EQ(r.runs.size(), 8u);
  EXPECT_EQ(seen.seeds, (std::vector<std::uint64_t>{7, 8, 7, 8, 7, 8, 7, 8}));
  EXPECT_EQ(seen.threads, std::set<int>{3});
  EXPECT_EQ(seen.time_limit, 1000.0);  // the per-run limit reaches the planner
  EXPECT_EQ(BenchOptions{}.time_limit, 0.1);
  EXPECT_EQ(instance(r, "paths/t12.txt").best_value, 6.0);
  EXPECT_EQ(instance(r, "paths/t14.txt").best_value, 10.0);
  EXPECT_EQ(instance(r, "tours/tiny.oplib").best_value, 30.0);
  EXPECT_EQ(instance(r, "tours/tiny.oplib").reference_status, "optimal");
  for (const RunRecord& run : r.runs) {
    EXPECT_TRUE(run.feasible) << run.instance;
    if (run.instance == "mission/small.json") {
      EXPECT_TRUE(std::isnan(run.gap));  // not in the CSV
      EXPECT_EQ(run.value, 8.0);
    } else {
      EXPECT_EQ(run.gap, 0.0) << run.instance;
    }
  }
  EXPECT_EQ(r.overall.runs, 8);
  EXPECT_EQ(r.overall.runs_with_reference, 6);
  EXPECT_EQ(r.overall.hits, 6);
  EXPECT_EQ(r.overall.instances_hit, 3);
  EXPECT_EQ(r.overall.mean_gap, 0.0);
  EXPECT_EQ(r.overall.max_gap, 0.0);
  EXPECT_EQ(r.overall.conflicts, 0);
  EXPECT_EQ(seen.stops_at_reference, 0);  // no target without stop_at_reference
}

TEST_F(BenchRunner, AggregatesGapsOverSeeds) {
  // Seeds 1, 2, 3: the optimum, nothing (direct start -> end), the optimum again.
  BenchOptions o = options(Mode::BestOnOddSeeds);
  o.filter = "paths/";
  o.seeds = 3;
  const BenchReport r = run_benchmark(o);
  ASSERT_EQ(r.runs.size(), 6u);
  const InstanceSummary& t12 = instance(r, "paths/t12.txt");
  EXPECT_EQ(t12.runs, 3);
  EXPECT_EQ(t12.hits, 2);
  EXPECT_EQ(t12.feasible_runs, 3);  // the direct route fits too, it just collects 0
  EXPECT_EQ(t12.best_value, 6.0);
  EXPECT_DOUBLE_EQ(t12.mean_value, 4.0);
  EXPECT_EQ(t12.best_gap, 0.0);
  EXPECT_DOUBLE_EQ(t12.mean_gap, 1.0 / 3.0);
  EXPECT_EQ(t12.max_gap, 1.0);
  EXPECT_EQ(t12.statuses, "feasible");
  EXPECT_EQ(r.overall.hits, 4);
  EXPECT_EQ(r.overall.instances_hit, 2);
  EXPECT_DOUBLE_EQ(r.overall.mean_gap, 1.0 / 3.0);
  EXPECT_EQ(r.overall.max_gap, 1.0);
  EXPECT_EQ(r.overall.mean_best_gap, 0.0);
}

TEST_F(BenchRunner, FiltersByNameAndSize) {
  BenchOptions o = options(Mode::Best);
  o.filter = "t1";
  EXPECT_EQ(run_benchmark(o).instances.size(), 2u);
  o.filter.clear();
  o.max_n = 4;  // the paths have 5 nodes; tiny.oplib and small.json 4
  const BenchReport r = run_benchmark(o);
  ASSERT_EQ(r.instances.size(), 2u);
  EXPECT_EQ(r.instances[0].instance, "mission/small.json");
  EXPECT_EQ(r.instances[1].instance, "tours/tiny.oplib");
}

TEST_F(BenchRunner, SizeFilterFromTheCsvSkipsLoading) {
  write(root_ / "paths" / "broken.txt", "12 1\n1 2\n");
  write(root_ / "reference.csv", "instance,n,reference,status\npaths/broken.txt,500,1,optimal\n");
  BenchOptions o = options(Mode::Best);
  o.max_n = 10;
  EXPECT_EQ(run_benchmark(o).instances.size(), 4u);  // broken.txt never read
  o.max_n = -1;
  try {
    run_benchmark(o);
    FAIL() << "a malformed instance must fail the benchmark";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.txt: line 2"), std::string::npos) << e.what();
  }
}

TEST_F(BenchRunner, AnInvalidRouteClaimedFeasibleIsALoudFailure) {
  BenchOptions o = options(Mode::LieOverTime);
  o.filter = "t12";
  try {
    run_benchmark(o);
    FAIL() << "expected an InternalError";
  } catch (const InternalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t12.txt"), std::string::npos) << m;
    EXPECT_NE(m.find("validator rejects"), std::string::npos) << m;
  }
}

TEST_F(BenchRunner, RunsWithoutAFeasibleRouteScoreZero) {
  BenchOptions o = options(Mode::NoRoute);
  o.filter = "paths/";
  const BenchReport r = run_benchmark(o);
  for (const RunRecord& run : r.runs) {
    EXPECT_FALSE(run.feasible);
    EXPECT_EQ(run.value, 0.0);
    EXPECT_EQ(run.gap, 1.0);
    EXPECT_EQ(run.status, SolveStatus::NoFeasible);
  }
  EXPECT_EQ(r.overall.feasible_runs, 0);
  EXPECT_EQ(r.overall.hits, 0);
}

TEST_F(BenchRunner, AProofStandsInForAMissingReference) {
  BenchOptions o = options(Mode::ProveOptimal);
  o.filter = "small.json";
  const BenchReport r = run_benchmark(o);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].reference_status, "proven");
  EXPECT_EQ(r.runs[0].reference, r.runs[0].value);
  EXPECT_EQ(r.runs[1].gap, 0.0);
  EXPECT_EQ(r.instances[0].statuses, "optimal");
}

TEST_F(BenchRunner, ContradictionsOfTheReferenceAreReported) {
  write(root_ / "reference.csv",
        "instance,n,reference,status\npaths/t12.txt,5,5,optimal\npaths/t14.txt,5,11,best-known\n");
  BenchOptions o = options(Mode::ProveOptimal);
  o.filter = "paths/";
  const BenchReport r = run_benchmark(o);
  EXPECT_NE(instance(r, "paths/t12.txt").conflict.find("above the optimal reference 5"),
            std::string::npos);
  EXPECT_NE(instance(r, "paths/t14.txt").conflict.find("proved 10 optimal, below"),
            std::string::npos);
  EXPECT_EQ(r.overall.conflicts, 2);
  EXPECT_NE(format_table(r).find("CONFLICTS"), std::string::npos);
}

TEST_F(BenchRunner, ABoundBelowTheReferenceIsAContradiction) {
  // t14's optimum is 10; a bound of 10.5 contradicts a reference of 11 but not one of 10.
  write(root_ / "reference.csv",
        "instance,n,reference,status\npaths/t12.txt,5,6,optimal\npaths/t14.txt,5,11,best-known\n");
  BenchOptions o = options(Mode::LowBound);
  o.filter = "paths/";
  const BenchReport r = run_benchmark(o);
  EXPECT_EQ(instance(r, "paths/t12.txt").conflict, "");
  EXPECT_NE(instance(r, "paths/t14.txt").conflict.find("bounds the weight by 10.5000, below"),
            std::string::npos)
      << instance(r, "paths/t14.txt").conflict;
  EXPECT_EQ(r.overall.conflicts, 1);
}

TEST_F(BenchRunner, StopAtReferenceGivesPlannersTheTarget) {
  Seen seen;
  BenchOptions o = options(Mode::Best, &seen);
  o.stop_at_reference = true;
  o.time_limit = -1.0;
  o.iterations = 50;
  const BenchReport r = run_benchmark(o);
  EXPECT_EQ(seen.stops_at_reference, 6);  // the three instances with a reference, 2 seeds
  EXPECT_LT(seen.time_limit, 0.0);
  EXPECT_EQ(seen.max_iterations, 50);
  EXPECT_EQ(r.overall.hits, 6);
}

TEST_F(BenchRunner, OptionsAreChecked) {
  BenchOptions o = options(Mode::Best);
  o.planner_factory = nullptr;
  o.planner = "no-such-planner";
  EXPECT_THROW(run_benchmark(o), InputError);
  o = options(Mode::Best);
  o.seeds = 0;
  EXPECT_THROW(run_benchmark(o), InputError);
  o = options(Mode::Best);
  o.reference_csvs = {(root_ / "missing.csv").string()};
  EXPECT_THROW(run_benchmark(o), IoError);
}

TEST_F(BenchRunner, TableAndCsvCarryEveryRun) {
  BenchOptions o = options(Mode::BestOnOddSeeds);
  o.filter = "paths/";
  const BenchReport r = run_benchmark(o);
  const std::string table = format_table(r);
  EXPECT_NE(table.find("paths/t12.txt"), std::string::npos);
  EXPECT_NE(table.find("hits     2/4 runs, 2/2 instances (best of 2)"), std::string::npos) << table;
  EXPECT_NE(table.find("gap      mean 50.000%, max 100.000%"), std::string::npos) << table;
  const std::string csv = runs_csv(r);
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].rfind("instance,n,seed,planner,value,reference,", 0), 0u);
  EXPECT_EQ(lines[1].rfind("paths/t12.txt,5,1,fake,6,6,optimal,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("paths/t12.txt,5,2,fake,0,6,optimal,1,", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find(",feasible,yes,"), std::string::npos) << lines[2];
}

TEST_F(BenchRunner, CommandLine) {
  const fs::path out = root_ / "out.csv";
  const fs::path stdout_file = root_ / "stdout.txt";
  const fs::path stderr_file = root_ / "stderr.txt";
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(AUVPLAN_CLI) + " bench " + args + " >" +
                            stdout_file.string() + " 2>" + stderr_file.string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  // A real planner end to end; its values are not asserted, only the report's shape.
  EXPECT_EQ(
      run(root_.string() + " --reference " + (root_ / "reference.csv").string() +
          " --planner auto --time-limit 0.05 --seeds 1 --filter paths/ --csv " + out.string()),
      0)
      << read_text_file(stderr_file.string());
  const std::string table = read_text_file(stdout_file.string());
  EXPECT_NE(table.find("paths/t14.txt"), std::string::npos) << table;
  EXPECT_NE(table.find("overall: planner auto"), std::string::npos) << table;
  EXPECT_NE(read_text_file(stderr_file.string()).find("[2/2]"), std::string::npos);
  const std::string csv = read_text_file(out.string());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);

  write(root_ / "bad.csv", "instance,n,reference,status\npaths/t12.txt,5,six,optimal\n");
  EXPECT_EQ(run(root_.string() + " --reference " + (root_ / "bad.csv").string()), 2);
  const std::string err = read_text_file(stderr_file.string());
  EXPECT_NE(err.find("bad.csv: line 2: reference: expected a number"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace auvplan
