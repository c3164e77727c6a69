// OPLib / TSPLIB and Tsiligirides readers: mapping to missions, TSPLIB distance rules
// checked against hand computations, every malformed sample, and the shared data sets.

#include "auvplan/io/oplib.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

const char* kTiny = R"(NAME : tiny
TYPE : OP
COMMENT : four nodes
DIMENSION : 4
COST_LIMIT : 30
EDGE_WEIGHT_TYPE : EUC_2D
NODE_COORD_SECTION
1 0 0
2 3 4
3 6 8
4 0 8.6
NODE_SCORE_SECTION
1 0
2 10
3 20
4 5
DEPOT_SECTION
1
-1
EOF
)";

// Message of the InputError `f` throws, or "" when it does not throw one.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double matrix_at(const MissionSpec& spec, std::size_t i, std::size_t j) {
  return (*spec.distance_matrix)[i * spec.waypoints.size() + j];
}

TEST(Oplib, MapsAnInstanceToAClosedTourMission) {
  const MissionSpec spec = oplib_spec_from_text(kTiny, "tiny.oplib");
  EXPECT_EQ(spec.name, "tiny");
  EXPECT_EQ(spec.description, "four nodes");
  EXPECT_EQ(spec.speed, 1.0);
  EXPECT_EQ(spec.time_available, 30.0);
  EXPECT_EQ(spec.start, "1");
  EXPECT_EQ(spec.destination, "1");
  ASSERT_EQ(spec.waypoints.size(), 4u);
  EXPECT_EQ(spec.edges.size(), 6u);
  for (const auto& e : spec.edges) EXPECT_FALSE(e.task.has_value());
  EXPECT_EQ(spec.waypoints[3].id, "4");
  EXPECT_TRUE(spec.waypoints[3].numeric_id);
  EXPECT_EQ(spec.waypoints[3].y, 8.6);
  EXPECT_FALSE(spec.waypoints[0].task.has_value());  // score 0: nothing to do there
  ASSERT_TRUE(spec.waypoints[2].task.has_value());
  EXPECT_EQ(spec.waypoints[2].task->priority, 20.0);
  EXPECT_EQ(spec.waypoints[2].task->risk, 1.0);
  EXPECT_EQ(spec.waypoints[2].task->duration, 0.0);

  // EUC_2D: nint(5) = 5, nint(10) = 10, nint(8.6) = 9, nint(sqrt(9 + 21.16) = 5.49) = 5.
  EXPECT_EQ(matrix_at(spec, 0, 1), 5.0);
  EXPECT_EQ(matrix_at(spec, 0, 2), 10.0);
  EXPECT_EQ(matrix_at(spec, 0, 3), 9.0);
  EXPECT_EQ(matrix_at(spec, 3, 1), 5.0);
  EXPECT_EQ(matrix_at(spec, 2, 2), 0.0);

  const Mission mission(spec);
  EXPECT_TRUE(mission.closed_tour());
  EXPECT_EQ(mission.node_weight(2), 20.0);
  EXPECT_EQ(mission.distance(0, 3), 9.0);
  EXPECT_EQ(mission.leg_time(0, 3), 9.0);
  // 1 -> 2 -> 3 -> 1: 5 + 5 + 10 = 20 <= 30, collects 10 + 20.
  const Route route{{0, 1, 2, 0}, {}};
  const ValidationReport report = validate(mission, route);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(report.travel_time, 20.0);
  EXPECT_EQ(evaluate(mission, route).weight, 30.0);
}

TEST(Oplib, DepotNeedNotBeNodeOne) {
  std::string text = kTiny;
  text.replace(text.find("DEPOT_SECTION\n1\n"), 16, "DEPOT_SECTION\n3\n");
  const MissionSpec spec = oplib_spec_from_text(text, "tiny.oplib");
  EXPECT_EQ(spec.start, "3");
  EXPECT_EQ(spec.destination, "3");
}

TEST(Oplib, NamesThatAreNotUtf8AreEscapedForTheJsonOutputs) {
  // The route file's "mission" is written as JSON: a raw 0xFF in NAME made solve exit 4.
  const std::string text =
      "NAME : b\xff\n"
      "TYPE : OP\nDIMENSION : 3\nCOST_LIMIT : 30\nEDGE_WEIGHT_TYPE : EUC_2D\n"
      "NODE_COORD_SECTION\n1 0 0\n2 3 4\n3 6 8\nNODE_SCORE_SECTION\n1 0\n2 10\n3 20\n"
      "DEPOT_SECTION\n1\n-1\nEOF\n";
  EXPECT_EQ(oplib_spec_from_text(text, "t.oplib").name, "b\\xff");
}

TEST(Oplib, NameFallsBackToTheFileStem) {
  std::string text = kTiny;
  text.erase(0, text.find('\n') + 1);
  EXPECT_EQ(oplib_spec_from_text(text, "dir/eil51-gen1-50.oplib").name, "eil51-gen1-50");
}

TEST(Oplib, HeaderSpellingsAreTolerated) {
  // "KEY: value", "KEY :value", tabs, CRLF line ends and lower-case keywords all occur.
  const std::string text =
      "name: x\r\nTYPE:OP\r\nDIMENSION\t:\t2\r\nCOST_LIMIT : 7.5\r\nEDGE_WEIGHT_TYPE: CEIL_2D\r\n"
      "NODE_COORD_SECTION\r\n1 0 0\r\n2 3 4.1\r\nNODE_SCORE_SECTION\r\n1 0\r\n2 1\r\n"
      "DEPOT_SECTION\r\n1 -1\r\n";  // no EOF
  const MissionSpec spec = oplib_spec_from_text(text, "x.oplib");
  EXPECT_EQ(spec.time_available, 7.5);
  EXPECT_EQ(matrix_at(spec, 0, 1), 6.0);  // ceil(sqrt(9 + 16.81) = 5.08)
}

TEST(TsplibDistance, HandComputedValues) {
  // EUC_2D: sqrt(144 + 9) = 12.37 -> 12 (eil51 nodes 1, 2); 12.5 rounds up.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Euc2d, 37, 52, 49, 49), 12.0);
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Euc2d, 0, 0, 12.5, 0), 13.0);
  // CEIL_2D: 5.08 -> 6; an exact 5 stays 5.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Ceil2d, 0, 0, 3, 4.1), 6.0);
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Ceil2d, 0, 0, 3, 4), 5.0);
  // ATT: r = sqrt((4501^2 + 1443^2) / 10) = 1494.699, nint 1495 >= r -> 1495 (att48 1, 2).
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Att, 6734, 1453, 2233, 10), 1495.0);
  // r = sqrt(10) = 3.162, nint 3 < r -> 4; r = sqrt(1000 / 10) = 10 exactly -> 10.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Att, 0, 0, 10, 0), 4.0);
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Att, 0, 0, 30, 10), 10.0);
  // MAN_2D / MAX_2D.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Man2d, 0, 0, 1.2, 2.4), 4.0);
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Max2d, 0, 0, 1.2, 2.6), 3.0);
}

TEST(TsplibDistance, GeoFollowsTheTsplibFormula) {
  // gr229 nodes 1 (68.58, 33.05) and 2 (64.34, 40.32): DDD.MM, so 68.58 is 68 deg 58 min.
  // lat1 = 3.141592 * (68 + 5 * 0.58 / 3) / 180 = 1.203700, lon1 = 0.585591,
  // lat2 = 1.127305, lon2 = 0.706840; RRR * acos(...) = 588.157 km -> (int)(588.157 + 1).
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Geo, 68.58, 33.05, 64.34, 40.32), 589.0);
  // Coincident nodes are 1 apart by the "+ 1.0" of the formula.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Geo, 10.3, -20.45, 10.3, -20.45), 1.0);
  // Negative coordinates truncate towards zero (-20.45 is -(20 deg 45 min)): symmetric.
  EXPECT_EQ(tsplib_distance(EdgeWeightType::Geo, 10.3, -20.45, -10.3, 20.45),
            tsplib_distance(EdgeWeightType::Geo, -10.3, 20.45, 10.3, -20.45));
}

std::string explicit_instance(const std::string& format, const std::string& weights,
                              const std::string& extra = "") {
  return "NAME : m\nTYPE : OP\nDIMENSION : 4\nCOST_LIMIT : 100\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
         "EDGE_WEIGHT_FORMAT : " +
         format + "\nEDGE_WEIGHT_SECTION\n" + weights + "\n" + extra +
         "NODE_SCORE_SECTION\n1 0\n2 1\n3 2\n4 3\nDEPOT_SECTION\n1\n-1\nEOF\n";
}

TEST(Oplib, ExplicitMatrixFormatsAgree) {
  // d12=1 d13=2 d14=3 d23=4 d24=5 d34=6, written in each layout (weights may span lines).
  const std::map<std::string, std::string> layouts = {
      {"FULL_MATRIX", "0 1 2 3\n1 0 4 5\n2 4 0 6\n3 5 6 0"},
      {"UPPER_ROW", "1 2 3\n4 5\n6"},
      {"LOWER_ROW", "1\n2 4\n3 5 6"},
      {"UPPER_DIAG_ROW", "0 1 2 3 0 4\n5 0 6 0"},
      {"LOWER_DIAG_ROW", "0\n1 0\n2 4 0\n3 5 6 0"},
      {"UPPER_COL", "1\n2 4\n3 5 6"},
      {"LOWER_DIAG_COL", "0 1 2 3 0 4 5 0 6 0"},
  };
  const double expected[4][4] = {{0, 1, 2, 3}, {1, 0, 4, 5}, {2, 4, 0, 6}, {3, 5, 6, 0}};
  for (const auto& [format, weights] : layouts) {
    SCOPED_TRACE(format);
    const MissionSpec spec = oplib_spec_from_text(explicit_instance(format, weights), "m.oplib");
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(matrix_at(spec, i, j), expected[i][j]);
    }
    EXPECT_EQ(spec.waypoints[2].x, 0.0);  // no coordinates: drawn at the origin
    const Mission mission(spec);
    EXPECT_EQ(mission.distance(1, 3), 5.0);
  }
}

TEST(Oplib, ExplicitInstancesTakeDisplayCoordinates) {
  const MissionSpec spec = oplib_spec_from_text(
      explicit_instance("UPPER_ROW", "1 2 3 4 5 6",
                        "DISPLAY_DATA_SECTION\n1 8.0 124.0\n2 1 2\n3 3 4\n4 5 6\n"),
      "m.oplib");
  EXPECT_EQ(spec.waypoints[0].x, 8.0);
  EXPECT_EQ(spec.waypoints[0].y, 124.0);
  EXPECT_EQ(matrix_at(spec, 0, 1), 1.0);  // the matrix, not the display coordinates
}

// Each malformed sample with the line and field its error must name.
const std::map<std::string, std::string>& bad_samples() {
  static const std::map<std::string, std::string> m = {
      {"dimension-not-integer", "line 3: DIMENSION: expected a positive integer, got \"abc\""},
      {"dimension-zero", "line 3: DIMENSION: expected a positive integer, got \"0\""},
      // Refused before the n x n matrix is allocated (20000 nodes took 3 GB, then exit 4).
      {"dimension-too-large", "line 3: DIMENSION: expected 2 to 5000 nodes, got 5001"},
      {"coord-too-large", "line 8: NODE_COORD_SECTION: coordinate -1e+200 is out of range"},
      {"score-too-large", "line 13: NODE_SCORE_SECTION: score of node 2 is 1e+25, at most 1e+12"},
      {"type-not-op", "line 2: TYPE: expected OP, got \"TSP\""},
      {"type-missing", "TYPE: missing"},
      {"cost-limit-missing", "COST_LIMIT: missing"},
      {"cost-limit-negative", "line 4: COST_LIMIT: expected a positive number, got \"-5\""},
      {"weight-type-unknown", "line 5: EDGE_WEIGHT_TYPE: expected one of"},
      {"header-unknown-no-colon",
       "line 5: TSPSOL: expected \"TSPSOL : value\" (a header line), a TSPLIB section keyword "
       "or EOF"},
      {"header-unknown-no-value", "line 5: TSPSOL: expected a value after ':'"},
      {"header-garbage", "line 5: TSP: expected \"TSP : value\" (a header line)"},
      {"header-twice", "line 5: DIMENSION: given twice (first on line 3)"},
      {"header-no-colon", "line 3: DIMENSION: expected \"DIMENSION : value\""},
      {"coord-wrong-count", "line 8: NODE_COORD_SECTION: expected \"node x y\", got 2 values"},
      {"coord-not-a-number", "line 8: NODE_COORD_SECTION: expected a coordinate, got \"3x\""},
      {"coord-node-out-of-range", "line 10: NODE_COORD_SECTION: node 7 is outside 1..4"},
      {"coord-node-twice", "line 10: NODE_COORD_SECTION: node 2 given twice (first on line 8)"},
      {"coord-node-missing", "line 6: NODE_COORD_SECTION: node 4 missing"},
      {"coord-section-missing", "NODE_COORD_SECTION: missing"},
      {"score-negative", "line 13: NODE_SCORE_SECTION: score of node 2 is negative"},
      {"score-section-missing", "NODE_SCORE_SECTION: missing"},
      {"depot-unterminated", "line 16: DEPOT_SECTION: not terminated by -1"},
      {"depot-two", "line 16: DEPOT_SECTION: an OP instance has one depot, got 2"},
      {"depot-unknown-node", "line 17: DEPOT_SECTION: node 9 is outside 1..4"},
      {"depot-section-missing", "DEPOT_SECTION: missing"},
      {"data-outside-section", "line 3: data: unexpected data \"1 2 3\" outside a section"},
      {"section-twice", "line 16: NODE_SCORE_SECTION: given twice (first on line 11)"},
      {"explicit-format-missing", "EDGE_WEIGHT_FORMAT: missing"},
      {"explicit-format-unknown", "line 6: EDGE_WEIGHT_FORMAT: expected one of"},
      {"explicit-matrix-short",
       "line 7: EDGE_WEIGHT_SECTION: expected 9 weights for FULL_MATRIX with DIMENSION 3, got 8"},
      {"explicit-matrix-long", "line 10: EDGE_WEIGHT_SECTION: more than the 9 weights"},
      {"explicit-matrix-asymmetric",
       "line 7: EDGE_WEIGHT_SECTION: FULL_MATRIX is not symmetric: w(1,2) = 1 but w(2,1) = 5"},
      {"explicit-weight-negative", "line 9: EDGE_WEIGHT_SECTION: negative edge weight -3"},
      {"explicit-section-missing", "EDGE_WEIGHT_SECTION: missing"},
      {"weight-section-not-explicit",
       "line 7: EDGE_WEIGHT_SECTION: only allowed with EDGE_WEIGHT_TYPE EXPLICIT"},
  };
  return m;
}

// Real OPLib instances carry header keywords beyond the spec's list ("TSPSOL : 1211" before
// COST_LIMIT): the file loads as if the line were absent, and the reader says it skipped it.
TEST(Oplib, LoadsAFileWithAnExtraHeaderKeywordAndNotesIt) {
  const std::string path = std::string(AUVPLAN_TEST_DATA) + "/good/tiny-tspsol.oplib";
  const std::string text = read_text_file(path);
  std::vector<std::string> notes;
  const Mission with(oplib_spec_from_text(text, path, &notes));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], path + ": line 4: header TSPSOL : 1211 is not an OP keyword; ignored");

  std::string without = text;
  without.erase(without.find("TSPSOL : 1211\n"), std::string("TSPSOL : 1211\n").size());
  std::vector<std::string> none;
  const Mission plain(oplib_spec_from_text(without, path, &none));
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(with.time_available(), 30.0);  // COST_LIMIT after the extra line is still read
  EXPECT_EQ(with.leg_time_matrix().data(), plain.leg_time_matrix().data());
  EXPECT_EQ(with.edge_weight_matrix().data(), plain.edge_weight_matrix().data());
  EXPECT_EQ(with.size(), plain.size());
}

TEST(Oplib, RefusesMalformedHeaderLinesWhateverTheKeyword) {
  const std::string base = std::string(kTiny);
  auto with_line = [&](const std::string& line) {
    std::string t = base;
    t.insert(t.find("COST_LIMIT"), line + "\n");
    return t;
  };
  // Known or not, a header line is "KEY : value".
  EXPECT_NE(input_error([&] {
              oplib_spec_from_text(with_line("TSPSOL 1211"), "t.oplib");
            }).find("t.oplib: line 5: TSPSOL: expected \"TSPSOL : value\""),
            std::string::npos);
  EXPECT_NE(input_error([&] {
              oplib_spec_from_text(with_line("TSPSOL :"), "t.oplib");
            }).find("t.oplib: line 5: TSPSOL: expected a value after ':'"),
            std::string::npos);
  EXPECT_NE(input_error([&] {
              oplib_spec_from_text(with_line("TSP#SOL : 1"), "t.oplib");
            }).find("t.oplib: line 5: TSP: expected \"TSP : value\""),
            std::string::npos);
  // No key at all: a line starting with ':' is data outside a section.
  EXPECT_NE(input_error([&] {
              oplib_spec_from_text(with_line(": 1211"), "t.oplib");
            }).find("t.oplib: line 5: data: unexpected data"),
            std::string::npos);
}

TEST(Oplib, EveryMalformedSampleNamesFileLineAndField) {
  const fs::path dir = fs::path(AUVPLAN_TEST_DATA) / "oplib-bad";
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    const auto it = bad_samples().find(stem);
    ASSERT_NE(it, bad_samples().end()) << "sample without an expected message";
    seen.insert(stem);
    const std::string path = entry.path().string();
    const std::string text = read_text_file(path);
    const std::string message = input_error([&] { oplib_spec_from_text(text, path); });
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;  // starts with the file
    EXPECT_NE(message.find(it->second), std::string::npos) << message;
  }
  EXPECT_EQ(seen.size(), bad_samples().size());  // no expectation without its file
}

TEST(Tsiligirides, MapsAnInstanceToAPathMission) {
  const std::string text = "15\t1\n0 0 0\n10 0 0\n3 4 7\n6.5 1 2.5\n";
  const MissionSpec spec = tsiligirides_spec_from_text(text, "set9/t_budget_15.txt");
  EXPECT_EQ(spec.name, "t_budget_15");
  EXPECT_EQ(spec.time_available, 15.0);
  EXPECT_EQ(spec.speed, 1.0);
  EXPECT_EQ(spec.start, "1");
  EXPECT_EQ(spec.destination, "2");
  ASSERT_EQ(spec.waypoints.size(), 4u);
  EXPECT_EQ(spec.edges.size(), 6u);
  EXPECT_FALSE(spec.distance_matrix.has_value());
  EXPECT_TRUE(spec.waypoints[3].numeric_id);
  EXPECT_EQ(spec.waypoints[3].task->priority, 2.5);

  const Mission mission(spec);
  EXPECT_FALSE(mission.closed_tour());
  // Real-valued: (3, 4) to (6.5, 1) is sqrt(3.5^2 + 3^2) = 4.609772, not rounded.
  EXPECT_DOUBLE_EQ(mission.distance(2, 3), std::sqrt(3.5 * 3.5 + 9.0));
  // 1 -> 3 -> 4 -> 2: 5 + 4.609772 + sqrt(3.5^2 + 1) = 13.25 <= 15, collects 9.5.
  const Route route{{0, 2, 3, 1}, {}};
  const ValidationReport report = validate(mission, route);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_DOUBLE_EQ(report.travel_time,
                   5.0 + std::sqrt(3.5 * 3.5 + 9.0) + std::sqrt(3.5 * 3.5 + 1.0));
  EXPECT_EQ(evaluate(mission, route).weight, 9.5);
}

TEST(Tsiligirides, MalformedFilesNameLineAndField) {
  const std::map<std::string, std::string> cases = {
      {"", "t.txt: Tmax P: missing"},
      {"15\n0 0 0\n1 1 0\n", "t.txt: line 1: Tmax P: expected the budget and the number"},
      {"x 1\n0 0 0\n1 1 0\n", "t.txt: line 1: Tmax: expected a number, got \"x\""},
      {"-3 1\n0 0 0\n1 1 0\n", "t.txt: line 1: Tmax: must be > 0"},
      {"15 2\n0 0 0\n1 1 0\n", "t.txt: line 1: P: only single-path instances"},
      {"15 1\n0 0 0\n1 1\n", "t.txt: line 3: x y score: expected 3 values, got 2"},
      {"15 1\n0 0 0\n\n1 y 0\n", "t.txt: line 4: y: expected a number, got \"y\""},
      {"15 1\n0 0 0\n1 1 -2\n", "t.txt: line 3: score: must be in [0, 1e+12], got -2"},
      {"15 1\n0 0 0\n1 1 1e25\n", "t.txt: line 3: score: must be in [0, 1e+12], got 1e+25"},
      {"15 1\n0 0 0\n1e200 1 2\n", "t.txt: line 3: x: coordinate 1e+200 is out of range"},
      {"15 1\n0 0 0\n", "t.txt: x y score: expected at least 2 nodes"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    const std::string message = input_error([&] { tsiligirides_spec_from_text(text, "t.txt"); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

TEST(Tsiligirides, MoreNodesThanAMissionHoldsAreRefusedWhileReading) {
  std::string text = "15 1\n";
  for (std::size_t i = 0; i <= kMaxWaypoints; ++i) text += fmt::format("{} 0 1\n", i);
  const std::string message = input_error([&] { tsiligirides_spec_from_text(text, "t.txt"); });
  EXPECT_NE(message.find("t.txt: line 5002: x y score: more than 5000 nodes"), std::string::npos)
      << message;
}

// --- the shared benchmark data (../shared/data), when present ---

const fs::path kShared = AUVPLAN_SHARED_DATA;

std::map<std::string, std::vector<std::string>> read_csv_rows(const fs::path& path) {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(read_text_file(path.string()));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    rows[fields.at(0)] = fields;
  }
  return rows;
}

TEST(SharedData, EveryOplibInstanceLoads) {
  const fs::path dir = kShared / "oplib";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " not present";
  const auto reference = read_csv_rows(dir / "reference.csv");
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".oplib") continue;
    const std::string rel = fs::relative(entry.path(), dir).generic_string();
    SCOPED_TRACE(rel);
    const MissionSpec spec =
        oplib_spec_from_text(read_text_file(entry.path().string()), entry.path().string());
    const Mission mission(spec);
    ++count;
    const auto it = reference.find(rel);
    ASSERT_NE(it, reference.end()) << "not in reference.csv";
    EXPECT_EQ(std::to_string(mission.size()), it->second.at(1));
    EXPECT_TRUE(mission.closed_tour());
    // Every OPLib budget admits at least depot -> nearest node -> depot.
    double best = kInfinity;
    for (NodeIndex v = 0; v < static_cast<NodeIndex>(mission.size()); ++v) {
      if (v != mission.start()) best = std::min(best, 2.0 * mission.distance(mission.start(), v));
    }
    EXPECT_LE(best, mission.time_available());
  }
  EXPECT_EQ(count, 135);
}

TEST(SharedData, EveryTsiligiridesInstanceLoads) {
  const fs::path dir = kShared / "tsiligirides";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " not present";
  const auto reference = read_csv_rows(dir / "reference.csv");
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".txt") continue;
    const std::string rel = fs::relative(entry.path(), dir).generic_string();
    SCOPED_TRACE(rel);
    const Mission mission(
        tsiligirides_spec_from_text(read_text_file(entry.path().string()), entry.path().string()));
    ++count;
    const auto it = reference.find(rel);
    ASSERT_NE(it, reference.end()) << "not in reference.csv";
    EXPECT_EQ(mission.time_available(), std::stod(it->second.at(1)));
    EXPECT_FALSE(mission.closed_tour());
    EXPECT_GE(mission.size(), 21u);
  }
  EXPECT_EQ(count, 49);
}

MissionSpec shared_oplib(const std::string& rel) {
  const fs::path path = kShared / "oplib" / rel;
  return oplib_spec_from_text(read_text_file(path.string()), path.string());
}

// One hand computation per EDGE_WEIGHT_TYPE / EDGE_WEIGHT_FORMAT in the data.
TEST(SharedData, DistancesMatchHandComputations) {
  if (!fs::exists(kShared / "oplib")) GTEST_SKIP() << "shared data not present";
  // EUC_2D, eil51 nodes 1 (37, 52) and 2 (49, 49): nint(12.369) = 12.
  EXPECT_EQ(matrix_at(shared_oplib("gen2/eil51-gen2-50.oplib"), 0, 1), 12.0);
  // ATT, att48 nodes 1 (6734, 1453) and 2 (2233, 10): 1495 (see TsplibDistance).
  EXPECT_EQ(matrix_at(shared_oplib("gen1/att48-gen1-50.oplib"), 0, 1), 1495.0);
  // GEO, gr229 nodes 1 (68.58, 33.05) and 2 (64.34, 40.32): 589.
  EXPECT_EQ(matrix_at(shared_oplib("gen1/gr229-gen1-50.oplib"), 0, 1), 589.0);
  // EXPLICIT LOWER_DIAG_ROW, hk48 rows "0", "273 0", "1272 999 0".
  const MissionSpec hk = shared_oplib("gen1/hk48-gen1-50.oplib");
  EXPECT_EQ(matrix_at(hk, 1, 0), 273.0);
  EXPECT_EQ(matrix_at(hk, 0, 2), 1272.0);
  EXPECT_EQ(matrix_at(hk, 2, 1), 999.0);
  // EXPLICIT UPPER_ROW, brazil58: row 1 starts "2635 2713", row 2 starts "314".
  const MissionSpec br = shared_oplib("gen1/brazil58-gen1-50.oplib");
  EXPECT_EQ(matrix_at(br, 0, 1), 2635.0);
  EXPECT_EQ(matrix_at(br, 2, 0), 2713.0);
  EXPECT_EQ(matrix_at(br, 1, 2), 314.0);
  // Node numbers and scores map 1:1 (eil51-gen2: "1 74", "2 15", "51 24"); the depot's
  // score counts, as in OPLib's reference values.
  const MissionSpec eil = shared_oplib("gen2/eil51-gen2-50.oplib");
  EXPECT_EQ(eil.waypoints[0].id, "1");
  EXPECT_EQ(eil.waypoints[0].task->priority, 74.0);
  EXPECT_EQ(eil.waypoints[1].task->priority, 15.0);
  EXPECT_EQ(eil.waypoints[50].id, "51");
  EXPECT_EQ(eil.waypoints[50].task->priority, 24.0);
}

TEST(SharedData, TsiligiridesDistancesAreUnrounded) {
  const fs::path path = kShared / "tsiligirides" / "set1" / "tsiligirides_problem_1_budget_05.txt";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not present";
  const Mission mission(tsiligirides_spec_from_text(read_text_file(path.string()), path.string()));
  // Nodes 1 (10.5, 14.4) and 2 (11.2, 14.1): sqrt(0.49 + 0.09) = 0.761577.
  EXPECT_DOUBLE_EQ(mission.distance(0, 1), std::sqrt(0.49 + 0.09));
  EXPECT_EQ(mission.time_available(), 5.0);
}

}  // namespace
}  // namespace auvplan
