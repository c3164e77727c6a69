// The planners' declared parameters: `auvplan params`, `--param help`, docs/parameters.md.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "auvplan/planners/registry.hpp"
#include "cli/cli_run.hpp"

namespace auvplan {
namespace {

using testing::run_cli;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A declaration changed without the docs (or the docs edited by hand) fails here: regenerate
// the tables with `auvplan params --markdown`.
TEST(ParamsDocs, EveryPlannersTableInTheDocsEqualsItsDeclaration) {
  const std::string docs = read_text(AUVPLAN_TEST_DATA "/../../docs/parameters.md");
  ASSERT_FALSE(docs.empty()) << "docs/parameters.md is missing";
  for (const auto& info : planner_catalogue()) {
    const std::string heading = "## `" + info.name + "`";
    const auto at = docs.find(heading);
    ASSERT_NE(at, std::string::npos) << "docs/parameters.md has no section " << heading;
    const std::string table = param_markdown_table(planner_params(info.name));
    const auto next = docs.find("\n## ", at + heading.size());
    const std::string section = docs.substr(at, next == std::string::npos ? next : next - at);
    EXPECT_NE(section.find(table), std::string::npos)
        << "docs/parameters.md's table for " << info.name
        << " differs from the declaration; it should read:\n"
        << table;
  }
}

TEST(ParamsCli, ListsEveryDeclaredParameterOfAPlanner) {
  for (const auto& info : planner_catalogue()) {
    const auto r = run_cli({"params", info.name});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& spec : planner_params(info.name)) {
      EXPECT_NE(r.out.find("\n" + spec.name + " "), std::string::npos)
          << info.name << " lacks " << spec.name << " in:\n"
          << r.out;
    }
  }
}

TEST(ParamsCli, ParamHelpListsTheChosenPlannersParametersAndExitsZero) {
  const auto r =
      run_cli({"solve", "no-such-mission.json", "--planner", "exact", "--param", "help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "exact parameters (--param key=value):\n" + param_listing(planner_params("exact")));
  const auto bad = run_cli({"solve", "m.json", "--planner", "magic", "--param", "help"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  EXPECT_NE(bad.err.find("unknown planner \"magic\""), std::string::npos) << bad.err;
}

TEST(ParamsCli, UnknownPlannerIsBadInput) {
  const auto r = run_cli({"params", "magic"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
}

}  // namespace
}  // namespace auvplan
