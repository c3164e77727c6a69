// Reference CSVs: both shared layouts, and every malformed case as an InputError.

#include "auvplan/analysis/reference.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReferenceCsv, ReadsTheOplibLayout) {
  const ReferenceTable t = ReferenceTable::parse(
      "instance,n,reference,status\n"
      "gen1/eil51-gen1-50.oplib,51,29,optimal\r\n"
      "\n"
      "# a comment\n"
      "gen2/pcb442-gen2-50.oplib , 442 , 14484 , best-known\n",
      "ref.csv");
  ASSERT_EQ(t.entries().size(), 2u);
  const ReferenceValue* r = t.find("gen2/pcb442-gen2-50.oplib");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->value, 14484.0);
  EXPECT_EQ(r->status, "best-known");
  EXPECT_EQ(r->n, 442);
  EXPECT_EQ(r->line, 5);
  EXPECT_FALSE(r->literature_best.has_value());
  EXPECT_EQ(t.find("gen1/eil51-gen1-50.oplib")->status, "optimal");
  EXPECT_EQ(t.find("./gen1/../gen1/eil51-gen1-50.oplib")->value, 29.0);  // normalised
  EXPECT_EQ(t.find("gen1/missing.oplib"), nullptr);
}

TEST(ReferenceCsv, ReadsTheTsiligiridesLayout) {
  const ReferenceTable t = ReferenceTable::parse(
      "instance,budget,optimum,literature_best\n"
      "set1/tsiligirides_problem_1_budget_75.txt,75,270,275\n",
      "ref.csv");
  const ReferenceValue* r = t.find("set1/tsiligirides_problem_1_budget_75.txt");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->value, 270.0);       // the proven optimum, not the literature's 275
  EXPECT_EQ(r->status, "optimal");  // an optimum column means proven
  EXPECT_EQ(r->literature_best, 275.0);
  EXPECT_FALSE(r->n.has_value());
}

TEST(ReferenceCsv, MinimalLayoutAndColumnOrder) {
  const ReferenceTable t = ReferenceTable::parse("reference,instance\n12.5,a.json\n", "ref.csv");
  EXPECT_EQ(t.find("a.json")->value, 12.5);
  EXPECT_EQ(t.find("a.json")->status, "reference");
}

TEST(ReferenceCsv, MalformedFilesAreInputErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "ref.csv: header: the file is empty"},
      {"\n# only a comment\n", "ref.csv: header: the file is empty"},
      {"name,reference\nx,1\n", "ref.csv: line 1: header: no \"instance\" column"},
      {"instance,n,status\nx,1,optimal\n",
       "ref.csv: line 1: header: no \"reference\" or \"optimum\" column"},
      {"instance,n,reference,status\na,5,10\n",
       "ref.csv: line 2: row: expected 4 fields (instance,n,reference,status), got 3"},
      {"instance,n,reference,status\na,5,10,optimal,x\n", "line 2: row: expected 4 fields"},
      {"instance,n,reference,status\na,5,ten,optimal\n",
       "ref.csv: line 2: reference: expected a number, got \"ten\""},
      {"instance,n,reference,status\na,5,,optimal\n",
       "line 2: reference: expected a number, got \"\""},
      {"instance,n,reference,status\na,5,-3,optimal\n",
       "line 2: reference: must be in [0, 1e+15], got -3"},
      {"instance,n,reference,status\na,5,1e308,optimal\n",
       "line 2: reference: must be in [0, 1e+15]"},
      // 1e300 cast to int64 was undefined behaviour (and --max-n then ignored the row).
      {"instance,n,reference,status\na,1e300,3,optimal\n",
       "line 2: n: expected a positive integer up to 1e9, got 1e+300"},
      {"instance,budget,optimum,literature_best\na,5,10,-1\n",
       "line 2: literature_best: must be in [0, 1e+15], got -1"},
      {"instance,n,reference,status\na,5.5,3,optimal\n", "line 2: n: expected a positive integer"},
      {"instance,n,reference,status\n,5,3,optimal\n", "line 2: instance: empty instance path"},
      {"instance,budget,optimum,literature_best\na,5,10,x\n",
       "line 2: literature_best: expected a number, got \"x\""},
      {"instance,n,reference,status\na,5,3,optimal\nb,5,3,optimal\n./a,5,4,optimal\n",
       "ref.csv: line 4: instance: \"./a\" listed twice (first on line 2)"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    const std::string message = input_error([&] { ReferenceTable::parse(text, "ref.csv"); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

TEST(ReferenceCsv, LoadedFilesMatchPathsRelativeToTheirFolder) {
  const fs::path dir = fs::temp_directory_path() / "auvplan_reference_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "data" / "gen1");
  std::ofstream(dir / "data" / "reference.csv") << "instance,reference\ngen1/x.oplib,7\n";
  const ReferenceTable t = ReferenceTable::load((dir / "data" / "reference.csv").string());
  EXPECT_EQ(t.find("gen1/x.oplib")->value, 7.0);
  ASSERT_NE(t.find_file((dir / "data" / "gen1" / "x.oplib").string()), nullptr);
  EXPECT_EQ(t.find_file((dir / "data" / "gen1" / ".." / "gen1" / "x.oplib").string())->value, 7.0);
  EXPECT_EQ(t.find_file((dir / "gen1" / "x.oplib").string()), nullptr);  // outside its folder
  EXPECT_EQ(ReferenceTable::parse("instance,reference\nx,1\n", "s").find_file("x"), nullptr);
  fs::remove_all(dir);
}

TEST(ReferenceCsv, SharedReferenceFilesParse) {
  const fs::path shared = AUVPLAN_SHARED_DATA;
  if (!fs::exists(shared / "oplib" / "reference.csv")) GTEST_SKIP() << "no shared data";
  const ReferenceTable oplib = ReferenceTable::load((shared / "oplib" / "reference.csv").string());
  EXPECT_EQ(oplib.entries().size(), 135u);
  EXPECT_EQ(oplib.find("gen2/kroA100-gen2-50.oplib")->value, 3212.0);
  EXPECT_EQ(oplib.find("gen2/kroA100-gen2-50.oplib")->status, "optimal");
  const ReferenceTable tsili =
      ReferenceTable::load((shared / "tsiligirides" / "reference.csv").string());
  EXPECT_EQ(tsili.entries().size(), 49u);
  // The README's three corrected literature values.
  const ReferenceValue* r = tsili.find("set1/tsiligirides_problem_1_budget_75.txt");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->value, 270.0);
  EXPECT_EQ(r->literature_best, 275.0);
  EXPECT_EQ(tsili.find("set2/tsiligirides_problem_2_budget_38.txt")->value, 360.0);
}

}  // namespace
}  // namespace auvplan
