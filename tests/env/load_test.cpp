// The environment step through load_problem, on files: the shipped example and malformed
// inputs in tests/data/env; and how load_problem tells the formats apart.
#include "auvplan/load/load.hpp"

#include <gtest/gtest.h>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

const std::string kData = AUVPLAN_TEST_DATA;

TEST(EnvLoad, ExampleMissionLoadsWithEveryEffect) {
  const std::string path = kData + "/../../examples/ocean/casco_bay.json";
  EnvironmentReport report;
  const Mission m = load_problem(path, report);
  EXPECT_EQ(m.size(), 25U);
  EXPECT_EQ(m.edges().size(), 62U);  // 10 of 72 cross the wreck zone
  ASSERT_EQ(report.notes.size(), 6U);
  EXPECT_NE(report.notes[1].find("first step"), std::string::npos);
  EXPECT_NE(report.notes[2].find("10 edges removed"), std::string::npos);
  EXPECT_NE(report.notes[5].find("the time budget binds"), std::string::npos);
  // The flood sets north-east: going north-east is faster than coming back.
  const NodeIndex a = m.find("0");
  const NodeIndex b = m.find("6");
  ASSERT_TRUE(m.has_edge(a, b));
  EXPECT_LT(m.transit_time(a, b), m.distance(a, b) / m.speed());
  EXPECT_GT(m.transit_time(b, a), m.distance(a, b) / m.speed());
}

// load_problem(tests/data/env/<file>) throws one InputError at `path` whose message holds
// `needle`.
void expect_input_error(const std::string& file, const std::string& path,
                        const std::string& needle) {
  SCOPED_TRACE(file);
  try {
    load_problem(kData + "/env/" + file);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(EnvLoad, MissingNetcdfFileNamesThePath) {
  expect_input_error("missing_current_file.json", "$.currents.file", "no_such_current.nc");
}

TEST(EnvLoad, BadZoneVertexNamesThePath) {
  expect_input_error("zone_bad_vertex.json", "$.no_go_zones[0].polygon[2].z", "");
}

TEST(EnvLoad, TinyIntegrationStepIsRefused) {
  // 1e-5 m took minutes per leg; 1e-300 overflowed the sample count to zero (no current).
  expect_input_error("current_step_tiny.json", "$.currents.step", "between 1 and 100000 metres");
}

TEST(EnvLoad, ZonesRemovingEveryEdgeSaySo) {
  expect_input_error("zone_removes_every_edge.json", "$.edges",
                     "all 1 edges were removed (1 by no-go zones");
}

TEST(DetectFormat, TsplibNamesAndNumbersDecide) {
  // A damaged or empty *.oplib gets the OPLib reader's message, not "Tmax P: missing".
  EXPECT_EQ(detect_format("", "a/empty.oplib"), ProblemFormat::Oplib);
  EXPECT_EQ(detect_format("1NAME: x\n", "x.op"), ProblemFormat::Oplib);
  EXPECT_EQ(detect_format("NAME : x\n", "x.txt"), ProblemFormat::Oplib);
  EXPECT_EQ(detect_format("  {\"format\": 1}", "x.txt"), ProblemFormat::MissionJson);
  // "inf 1" is a Tsiligirides header with a bad budget, not an unknown TSPLIB keyword.
  EXPECT_EQ(detect_format("inf 1\n0 0 0\n", "x.txt"), ProblemFormat::Tsiligirides);
  EXPECT_EQ(detect_format("15 1\n0 0 0\n"), ProblemFormat::Tsiligirides);
}

}  // namespace
}  // namespace auvplan

namespace auvplan {
namespace {

// The pipeline from text (the service's) gives the Mission the file gives, notes included.
TEST(LoadText, TextLoadsAsTheFileDoes) {
  const std::string path = kData + "/../../examples/ocean/casco_bay.json";
  EnvironmentReport from_file;
  const Mission a = load_problem(path, from_file);
  EnvironmentReport from_text;
  const Mission b = load_problem_text(read_text_file(path), path, {}, &from_text);
  EXPECT_EQ(from_text.notes, from_file.notes);
  EXPECT_EQ(a.edges().size(), b.edges().size());
  EXPECT_EQ(a.leg_time_matrix().data(), b.leg_time_matrix().data());
  EXPECT_EQ(a.time_available(), b.time_available());
}

TEST(LoadText, MissionJsonOnlyAndNoFilesAsTheServiceAsks) {
  const std::string oplib = read_text_file(kData + "/good/berlin52-gen4-60.oplib");
  EXPECT_EQ(load_problem_text(oplib, "body").size(), 52u);  // detected by content
  const LoadOptions service{.mission_json_only = true, .refuse_files = true};
  try {
    load_problem_text(oplib, "body", service);
    ADD_FAILURE() << "an OPLib body was accepted as mission JSON";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
  const std::string casco = read_text_file(kData + "/../../examples/ocean/casco_bay.json");
  try {
    load_problem_text(casco, "body", service);
    ADD_FAILURE() << "a section naming a file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents.file") << e.what();
  }
}

TEST(LoadText, TheReadersNotesReachTheReport) {
  const std::string path = kData + "/good/tiny-tspsol.oplib";
  EnvironmentReport report;
  const Mission m = load_problem(path, report);
  EXPECT_EQ(m.size(), 4u);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("TSPSOL : 1211 is not an OP keyword; ignored"), std::string::npos);
}

}  // namespace
}  // namespace auvplan
