// `auvplan solve` on every malformed mission: exit code 2, one line on stderr naming the
// file, and no output file (nor a leftover temporary) written. Also bad flags, and output
// paths that are links or pipes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cli/cli_run.hpp"

namespace auvplan {
namespace {

using testing::run_cli;
using testing::TempDir;

std::vector<std::string> corpus_files() {
  std::ifstream in(std::string(AUVPLAN_TEST_DATA) + "/bad/expected.txt");
  std::vector<std::string> files;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    files.push_back(line.substr(0, line.find('\t')));
  }
  return files;
}

TEST(CliBadInput, SolveRejectsEveryCorpusFileWithExitCode2AndNoOutput) {
  const auto files = corpus_files();
  ASSERT_GE(files.size(), 30U);
  for (const auto& name : files) {
    SCOPED_TRACE(name);
    const TempDir dir;
    const std::string mission = std::string(AUVPLAN_TEST_DATA) + "/bad/" + name;
    const auto r = run_cli({"solve", mission, "--out", dir.file("route.json"), "--planner", "ga",
                            "--iterations", "5"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err_lines(), 1U) << r.err;
    EXPECT_EQ(r.err.rfind("auvplan: error: ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find(mission), std::string::npos) << r.err;
    EXPECT_TRUE(dir.entries().empty()) << "left behind: " << dir.entries().front();
  }
}

TEST(CliBadInput, MissingMissionFileIsAnIoErrorExitCode3) {
  const TempDir dir;
  const auto r = run_cli({"solve", dir.file("no-such-mission.json"), "--out", dir.file("r.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find("no-such-mission.json"), std::string::npos) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliBadInput, DirectoryAsMissionIsAnIoError) {
  const TempDir dir;
  const auto r = run_cli({"solve", dir.path().string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
}

TEST(CliBadInput, UnknownOptionIsExitCode2OnOneLine) {
  const auto r =
      run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json", "--no-such-flag"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
}

TEST(CliBadInput, UnknownPlannerIsExitCode2OnOneLine) {
  const TempDir dir;
  const auto r = run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json", "--planner",
                          "simulated-annealing", "--out", dir.file("r.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find("simulated-annealing"), std::string::npos) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliBadInput, PlannerParameterErrorsNameTheCliFlags) {
  // The service names the same problems "$.planner" / "$.params.KEY"; the CLI keeps its flags.
  const TempDir dir;
  const std::string mission = std::string(AUVPLAN_TEST_DATA) + "/good/small.json";
  auto r = run_cli({"solve", mission, "--param", "pool=x", "--out", dir.file("r.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "auvplan: error: --param pool (planner auto): expected an integer, got \"x\"\n");
  r = run_cli({"solve", mission, "--planner", "magic", "--out", dir.file("r.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err,
            "auvplan: error: --planner: unknown planner \"magic\"; expected one of: auto, exact, "
            "ils, ga, pso\n");
}

TEST(CliBadInput, NewlineInAnIdStaysOnOneLine) {
  const TempDir dir;
  const std::string mission = dir.file("newline-id.json");
  std::ofstream(mission) << R"({"format": "auvplan-mission/1", "vehicle": {"speed": 1},
    "time_available": 10, "start": "a\nb", "destination": "c",
    "waypoints": [{"id": "c", "x": 0, "y": 0}, {"id": "e", "x": 1, "y": 0}],
    "edges": [{"from": "c", "to": "e"}]})";
  const auto r = run_cli({"solve", mission});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find(R"(unknown waypoint id "a\nb")"), std::string::npos) << r.err;
}

TEST(CliBadInput, LargeGarbageFileIsRejectedQuickly) {
  // 50 MB that starts like JSON: the parser must stop at the first bad byte, not hang.
  const TempDir dir;
  const std::string mission = dir.file("garbage.json");
  {
    std::ofstream out(mission, std::ios::binary);
    std::string block(1 << 20, '\0');
    for (std::size_t k = 0; k < block.size(); ++k)
      block[k] = static_cast<char>((k * 131 + 7) % 251);
    block[0] = '{';
    for (int k = 0; k < 50; ++k) out << block;
  }
  const auto r = run_cli({"solve", mission, "--out", dir.file("r.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find("invalid JSON"), std::string::npos) << r.err;
}

TEST(CliBadInput, OutOfMemoryNamesTheFileAndWhatItNeedsExitCode3) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#endif
  // 4000 waypoints on a ring: a small file whose matrices (28 bytes per ordered pair, 448 MB)
  // cannot be had under a 300 MB address-space limit.
  const TempDir dir;
  const std::string mission = dir.file("ring.json");
  {
    std::ofstream out(mission);
    constexpr int n = 4000;
    out << R"({"format": "auvplan-mission/1", "vehicle": {"speed": 2}, "time_available": 1e6,
      "start": 1, "destination": 2, "waypoints": [)";
    for (int i = 1; i <= n; ++i) {
      out << (i > 1 ? "," : "") << R"({"id": )" << i << R"(, "x": )" << i << R"(, "y": 0})";
    }
    out << R"(], "edges": [)";
    for (int i = 1; i <= n; ++i) {
      out << (i > 1 ? "," : "") << R"({"from": )" << i << R"(, "to": )" << (i % n + 1) << "}";
    }
    out << "]}";
  }
  const auto r = run_cli({"solve", mission, "--out", dir.file("r.json")}, "ulimit -v 300000; ");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find(mission + ": not enough memory to load it (4000 waypoints: the "
                                 "mission's matrices alone take 448 MB)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(CliBadInput, DeeplyNestedArraysAreRejectedNotOverflowed) {
  const TempDir dir;
  const std::string mission = dir.file("nested.json");
  std::ofstream(mission) << "{\"format\": \"auvplan-mission/1\", \"currents\": "
                         << std::string(1000000, '[') << std::string(1000000, ']') << "}";
  const auto r = run_cli({"solve", mission});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find("nested deeper"), std::string::npos) << r.err;
}

TEST(CliBadInput, NonFiniteNumbersInFlagsAreExitCode2) {
  // CLI::Range lets NaN through; inf as a time limit made the run endless.
  const std::string mission = std::string(AUVPLAN_TEST_DATA) + "/good/small.json";
  const std::vector<std::vector<std::string>> cases = {
      {"solve", mission, "--phi1", "nan"},
      {"solve", mission, "--gamma", "inf"},
      {"solve", mission, "--time-limit", "inf"},
      {"solve", mission, "--time-limit", "1e308"},
      {"solve", mission, "--time-limit", "-0.5"},
      {"evaluate", "r.json", "-m", mission, "--beta", "nan"},
      // CLI11 turned these into 2^64 - 1 and ran.
      {"solve", mission, "--seed", "-1"},
      {"generate", "-n", "5", "--seed", "18446744073709551616"},
  };
  for (const auto& args : cases) {
    SCOPED_TRACE(args[args.size() - 2] + " " + args.back());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err_lines(), 1U) << r.err;
    EXPECT_NE(r.err.find(args[args.size() - 2]), std::string::npos) << r.err;
  }
}

TEST(CliOutput, ASymbolicLinkIsWrittenThroughAndKept) {
  const TempDir dir;
  std::ofstream(dir.file("target.json")) << "old";
  std::filesystem::create_symlink("target.json", dir.file("link.json"));
  const auto r = run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json",
                          "--iterations", "5", "-q", "--out", dir.file("link.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link.json")));
  std::ifstream in(dir.file("target.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("auvplan-route/1"), std::string::npos);
  EXPECT_EQ(dir.entries().size(), 2U);  // no temporary left beside either
}

TEST(CliOutput, ANamedPipeIsWrittenIntoNotReplaced) {
  // The same path as /dev/null or /dev/stdout: renaming a temporary over it would replace
  // the device with a plain file.
  const TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // a reader, so writing won't block
  ASSERT_GE(fd, 0);
  const auto r = run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json",
                          "--iterations", "5", "-q", "--out", fifo});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::filesystem::status(fifo).type(), std::filesystem::file_type::fifo);
  char buffer[64] = {};
  const auto got = ::read(fd, buffer, sizeof buffer - 1);
  ::close(fd);
  ASSERT_GT(got, 0);
  EXPECT_EQ(std::string(buffer, static_cast<std::size_t>(got)).rfind("{", 0), 0U);
}

}  // namespace
}  // namespace auvplan
