// The export and plot subcommands end to end through the built binary.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "auvplan/io/files.hpp"
#include "export/export_fixtures.hpp"
#include "export/xml_check.hpp"

namespace auvplan {
namespace {

class CliExport : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs this fixture's tests in parallel.
    dir_ = std::filesystem::temp_directory_path() /
           ("auvplan_cli_export_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    write_file_atomic(file("mission.json"), test::geo_mission_json().dump());
    write_file_atomic(file("route.json"),
                      R"({"format": "auvplan-route/1", "route": [0, 1, 2, 3, 0],
                          "convergence": [-1, -2, null, -4]})");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  int run(const std::string& args) const {
    const std::string cmd = std::string(AUVPLAN_CLI) + " " + args + " 2>" + file("stderr.txt");
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::filesystem::path dir_;
};

TEST_F(CliExport, EveryFormatIsWritten) {
  for (const char* f : {"geojson", "kml", "csv", "moos", "qgc-plan", "qgc-wpl"}) {
    const std::string out = file(std::string("route.") + f);
    ASSERT_EQ(run(fmt::format("export {} --mission {} --format {} --out {}", file("route.json"),
                              file("mission.json"), f, out)),
              0)
        << f << ": " << read_text_file(file("stderr.txt"));
    EXPECT_FALSE(read_text_file(out).empty()) << f;
  }
  const auto geojson = nlohmann::json::parse(read_text_file(file("route.geojson")));
  EXPECT_EQ(geojson["features"].size(), 6U);
  // The environment step's counts reach the terminal.
  EXPECT_NE(read_text_file(file("stderr.txt")).find("environment: no-go zone"), std::string::npos);
}

TEST_F(CliExport, BadFormatAndMissingOriginExitTwo) {
  EXPECT_EQ(run(fmt::format("export {} --mission {} --format gpx --out {}", file("route.json"),
                            file("mission.json"), file("x"))),
            2);
  auto doc = test::geo_mission_json();
  doc.erase("origin");
  doc.erase("no_go_zones");
  doc["waypoints"] =
      nlohmann::json::parse(R"([{"id": 0, "x": 0, "y": 0}, {"id": 1, "x": 0, "y": 1000},
      {"id": 2, "x": 1000, "y": 1000}, {"id": 3, "x": 1000, "y": 0}])");
  write_file_atomic(file("local.json"), doc.dump());
  EXPECT_EQ(run(fmt::format("export {} --mission {} --format kml --out {}", file("route.json"),
                            file("local.json"), file("x.kml"))),
            2);
  EXPECT_NE(read_text_file(file("stderr.txt")).find("$.origin"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(file("x.kml")));
  EXPECT_EQ(run(fmt::format("export {} --mission {} --format csv --out {}", file("route.json"),
                            file("local.json"), file("x.csv"))),
            0);
}

TEST_F(CliExport, LegsThatDoNotFitTheMissionNameTheRouteFileOneLineExitTwo) {
  // 0 -> 2 is no edge of the mission; the message named the mission file, not the route's.
  write_file_atomic(file("bad.json"), R"({"format": "auvplan-route/1", "route": [0, 1, 3, 0]})");
  const std::string no_edge = fmt::format(
      "auvplan: error: {}: $.route[2]: leg \"1\"-\"3\" is not an edge of mission {} "
      "(never there, or removed by a no-go zone or the bathymetry)\n",
      file("bad.json"), file("mission.json"));
  for (const std::string& command :
       {fmt::format("export {} --mission {} --format csv --out {}", file("bad.json"),
                    file("mission.json"), file("x.csv")),
        fmt::format("plot {} --mission {} --out {}", file("bad.json"), file("mission.json"),
                    file("x.svg"))}) {
    SCOPED_TRACE(command);
    EXPECT_EQ(run(command + " --quiet"), 2);
    EXPECT_EQ(read_text_file(file("stderr.txt")), no_edge);
  }
  EXPECT_FALSE(std::filesystem::exists(file("x.csv")));
  EXPECT_FALSE(std::filesystem::exists(file("x.svg")));
  // A current faster than the vehicle makes every leg but the eastward ones unusable.
  auto doc = test::geo_mission_json();
  doc["currents"] = {{"type", "uniform"}, {"east", 2.0}, {"north", 0.0}};
  write_file_atomic(file("strong.json"), doc.dump());
  EXPECT_EQ(run(fmt::format("export {} --mission {} --format kml --out {} --quiet",
                            file("route.json"), file("strong.json"), file("x.kml"))),
            2);
  EXPECT_EQ(read_text_file(file("stderr.txt")),
            fmt::format("auvplan: error: {}: $.route[1]: leg \"0\"-\"1\" is unusable in mission "
                        "{}: it cannot be made good against the current\n",
                        file("route.json"), file("strong.json")));
}

TEST_F(CliExport, PlotWritesWellFormedSvg) {
  ASSERT_EQ(run(fmt::format("plot {} --mission {} --out {}", file("route.json"),
                            file("mission.json"), file("route.svg"))),
            0)
      << read_text_file(file("stderr.txt"));
  const auto all = test::parse_xml(read_text_file(file("route.svg")));
  int polylines = 0;
  for (const auto& e : all) polylines += e.name == "polyline" ? 1 : 0;
  EXPECT_EQ(polylines, 2);  // depth profile + convergence (null entries skipped)
}

}  // namespace
}  // namespace auvplan
