// The environment step through load_problem, on files: the shipped example and malformed
// inputs in tests/data/env.
#include "auvplan/io/load.hpp"

#include <gtest/gtest.h>

#include "auvplan/env/prepare.hpp"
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

TEST(EnvLoad, MissingNetcdfFileNamesThePath) {
  try {
    load_problem(kData + "/env/missing_current_file.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents.file");
    EXPECT_NE(std::string(e.what()).find("no_such_current.nc"), std::string::npos);
  }
}

TEST(EnvLoad, BadZoneVertexNamesThePath) {
  try {
    load_problem(kData + "/env/zone_bad_vertex.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.no_go_zones[0].polygon[2].z");
  }
}

}  // namespace
}  // namespace auvplan
