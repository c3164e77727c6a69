// The generate / demo / experiment subcommands, run as a user would.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

// One folder per test: ctest may run these tests in parallel.
fs::path scratch(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "auvplan_scenario_cli" /
                       (std::string(test->test_suite_name()) + "." + test->name());
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p;
}

// Runs the CLI with `args`; stdout and stderr go to files. Returns the exit code.
int cli(const std::string& args, std::string* out = nullptr, std::string* err = nullptr) {
  const fs::path o = scratch("stdout.txt");
  const fs::path e = scratch("stderr.txt");
  const std::string command = std::string("\"") + AUVPLAN_CLI + "\" " + args + " >\"" + o.string() +
                              "\" 2>\"" + e.string() + "\"";
  const int status = std::system(command.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  if (out != nullptr) *out = slurp(o);
  if (err != nullptr) *err = slurp(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GenerateCli, PresetIsDeterministicAndHasThePapersSize) {
  const fs::path a = scratch("g1a.json");
  const fs::path b = scratch("g1b.json");
  std::string out;
  ASSERT_EQ(cli("generate --preset G1 --seed 5 --out \"" + a.string() + "\"", &out), 0);
  EXPECT_NE(out.find("1197 edges"), std::string::npos) << out;
  ASSERT_EQ(cli("generate --preset G1 --seed 5 -o \"" + b.string() + "\""), 0);
  const std::string text = read(a);
  EXPECT_EQ(text, read(b));
  const auto doc = nlohmann::json::parse(text);
  EXPECT_EQ(doc["format"], "auvplan-mission/1");
  EXPECT_EQ(doc["waypoints"].size(), 50U);
  EXPECT_EQ(doc["edges"].size(), 1197U);
  EXPECT_EQ(doc["start"], 1);
  EXPECT_EQ(doc["destination"], 50);
  EXPECT_EQ(doc["time_available"], 25200.0);
}

TEST(GenerateCli, StdoutAndOptions) {
  std::string out;
  ASSERT_EQ(cli("generate --waypoints 8 --edges 12 --closed-tour --allow-transit --node-tasks "
                "--time-available 9000 --seed 3",
                &out),
            0);
  const auto doc = nlohmann::json::parse(out);
  EXPECT_EQ(doc["edges"].size(), 12U);
  EXPECT_EQ(doc["destination"], 1);
  EXPECT_EQ(doc["allow_transit"], true);
  EXPECT_EQ(doc["time_available"], 9000.0);
  EXPECT_FALSE(doc["edges"][0].contains("task"));
  EXPECT_TRUE(doc["waypoints"][3].contains("task"));

  ASSERT_EQ(
      cli("generate --preset montecarlo --seed 2 --priority 2 4 --risk 1 2 --duration 0 10", &out),
      0);
  const auto mc = nlohmann::json::parse(out);
  EXPECT_EQ(mc["time_available"], 30600.0);
  for (const auto& e : mc["edges"]) {
    EXPECT_GE(e["task"]["priority"].get<double>(), 2.0);
    EXPECT_LE(e["task"]["priority"].get<double>(), 4.0);
    EXPECT_LE(e["task"]["risk"].get<double>(), 2.0);
    EXPECT_LE(e["task"]["duration"].get<double>(), 10.0);
  }
}

TEST(GenerateCli, BadValuesExitTwoAndWriteNothing) {
  const fs::path p = scratch("bad.json");
  std::string err;
  EXPECT_EQ(cli("generate --waypoints 10 --edges 46 --out \"" + p.string() + "\"", nullptr, &err),
            2);
  EXPECT_NE(err.find("--edges"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(cli("generate --waypoints 10 --edges 8", nullptr, &err), 2);
  EXPECT_EQ(cli("generate --preset G1 --edges 5000", nullptr, &err), 2);
  EXPECT_EQ(cli("generate --preset G7", nullptr, &err), 2);
  EXPECT_EQ(cli("generate", nullptr, &err), 2);
  EXPECT_NE(err.find("--preset"), std::string::npos) << err;
  EXPECT_EQ(cli("generate --waypoints 1", nullptr, &err), 2);
  EXPECT_EQ(cli("generate --preset G1 --risk 0 5", nullptr, &err), 2);
  EXPECT_EQ(cli("generate --preset G1 --time-available -5", nullptr, &err), 2);
}

TEST(GenerateCli, HelpDescribesEveryOption) {
  std::string out;
  ASSERT_EQ(cli("generate --help", &out), 0);
  for (const char* option : {"--preset", "--waypoints", "--edges", "--seed", "--time-available",
                             "--out", "--closed-tour", "--allow-transit", "--node-tasks"}) {
    EXPECT_NE(out.find(option), std::string::npos) << option;
  }
  ASSERT_EQ(cli("experiment table2 --help", &out), 0);
  EXPECT_NE(out.find("--seeds"), std::string::npos);
  ASSERT_EQ(cli("experiment montecarlo --help", &out), 0);
  EXPECT_NE(out.find("--runs"), std::string::npos);
  ASSERT_EQ(cli("experiment fig7 --help", &out), 0);
  EXPECT_NE(out.find("--iterations"), std::string::npos);
  ASSERT_EQ(cli("demo --help", &out), 0);
  EXPECT_NE(out.find("--save-mission"), std::string::npos);
}

TEST(GenerateCli, GeneratedMissionSolves) {
  const fs::path mission = scratch("small.json");
  const fs::path route = scratch("small-route.json");
  ASSERT_EQ(cli("generate --waypoints 15 --edges 60 --seed 4 --out \"" + mission.string() + "\""),
            0);
  std::string out;
  const int code = cli("solve \"" + mission.string() +
                           "\" --planner auto"
                           " --seed 2 --time-limit 2 --out \"" +
                           route.string() + "\"",
                       &out);
  ASSERT_EQ(code, 0) << out;
  const auto doc = nlohmann::json::parse(read(route));
  EXPECT_EQ(doc["format"], "auvplan-route/1");
  EXPECT_EQ(doc["route"].front(), 1);
  EXPECT_EQ(doc["route"].back(), 15);
  EXPECT_EQ(doc["metrics"]["feasible"], true);
  // The route file passes `evaluate` against the generated mission.
  EXPECT_EQ(cli("evaluate \"" + route.string() + "\" --mission \"" + mission.string() + "\""), 0);
}

TEST(DemoCli, RunsAndPrintsTheComparison) {
  const fs::path saved = scratch("demo-mission.json");
  std::string out;
  std::string err;
  ASSERT_EQ(cli("demo --time-limit 0.3 --save-mission \"" + saved.string() + "\"", &out, &err), 0)
      << out << err;
  EXPECT_NE(out.find("Table II-style comparison"), std::string::npos) << out;
  EXPECT_NE(out.find("Routes (Table I style)"), std::string::npos);
  EXPECT_NE(out.find("demo-G1"), std::string::npos);
  const auto doc = nlohmann::json::parse(read(saved));
  EXPECT_EQ(doc["edges"].size(), 1197U);
}

TEST(ExperimentCli, MonteCarloWritesOneCsvLinePerRun) {
  const fs::path csv = scratch("mc.csv");
  const fs::path summary = scratch("mc-summary.csv");
  std::string out;
  ASSERT_EQ(cli("experiment montecarlo --runs 2 --iterations 10 --time-limit 5 --threads 2 -q "
                "--csv \"" +
                    csv.string() + "\" --summary-csv \"" + summary.string() + "\"",
                &out),
            0)
      << out;
  std::istringstream in(read(csv));
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 1 + 2 * 2);  // a header, then a line for each run of GA and of PSO
  EXPECT_NE(out.find("Fig. 8 Monte Carlo"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(summary));
  EXPECT_EQ(cli("experiment montecarlo --runs 0"), 2);
  EXPECT_EQ(cli("experiment table2 --planners nonsense --seeds 1"), 2);
  EXPECT_EQ(cli("experiment"), 2);
}

}  // namespace
}  // namespace auvplan
