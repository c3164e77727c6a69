// The streaming mission reader (files and text: the waypoints and edges arrays converted
// element by element, no DOM of the whole document) reports exactly what the DOM reader
// reports: the same spec for every good file, the same first error for every bad one.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auvplan/io/file_chunks.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

// What reading produced: the spec as JSON, or the error's source, path and message.
struct Outcome {
  std::string spec;
  std::string source;
  std::string path;
  std::string message;
  bool operator==(const Outcome&) const = default;
};

std::ostream& operator<<(std::ostream& os, const Outcome& o) {
  return os << (o.spec.empty() ? "error [" + o.path + "] " + o.message : "spec " + o.spec);
}

template <class Read>
Outcome outcome(Read read) {
  try {
    const Mission m(read());
    return {mission_spec_to_json(m.spec()).dump(), "", "", ""};
  } catch (const InputError& e) {
    return {"", e.source(), e.path(), e.what()};
  }
}

// The reference: the whole document parsed into a DOM, then converted.
Outcome from_dom(const std::string& text, const std::string& source) {
  return outcome([&] { return mission_spec_from_json(parse_json_text(text, source), source); });
}

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const char* dir : {"/bad", "/good"}) {
    for (const auto& entry : fs::directory_iterator(std::string(AUVPLAN_TEST_DATA) + dir)) {
      const auto name = entry.path().filename().string();
      if (entry.path().extension() == ".json" && name.find(".route.") == std::string::npos) {
        files.push_back(entry.path());
      }
    }
  }
  return files;
}

class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    path_ = (fs::temp_directory_path() / ("auvplan_stream_" + std::to_string(::getpid()) + "_" +
                                          std::to_string(count_++) + ".json"))
                .string();
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  static inline int count_ = 0;
  std::string path_;
};

TEST(MissionStream, CorpusGivesTheDomReadersOutcome) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 80U);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const std::string text = read_text_file(file.string());
    const Outcome expected = from_dom(text, file.string());
    EXPECT_EQ(outcome([&] { return read_mission_spec_file(file.string()); }), expected);
    EXPECT_EQ(outcome([&] { return mission_spec_from_text(text, file.string()); }), expected);
  }
}

std::string mission(const std::string& waypoints, const std::string& edges,
                    const std::string& format = "auvplan-mission/1") {
  return R"({"format": ")" + format +
         R"(", "vehicle": {"speed": 1}, "time_available": 100, "start": "a",
  "destination": "b", "waypoints": )" +
         waypoints + R"(, "edges": )" + edges + "}";
}

const std::string kWaypoints = R"([{"id": "a", "x": 0, "y": 0}, {"id": "b", "x": 3, "y": 4}])";
const std::string kEdges = R"([{"from": "a", "to": "b", "task": {"priority": 1, "risk": 1}}])";

// Cases where reading the elements as they come could report a different first error.
TEST(MissionStream, FirstErrorIsTheOneTheWholeDocumentGives) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      // An element error, then a syntax error later in the file: the syntax error.
      {mission(kWaypoints, R"([{"from": "a", "to": 1.5}])") + " x", "invalid JSON"},
      // An element error, then a duplicate key later: the duplicate key.
      {R"({"edges": [{"form": "a"}], "format": "auvplan-mission/1", "format": "x"})",
       "$.format: duplicate key"},
      // An element error, but the format is wrong: the format.
      {mission(kWaypoints, R"([{"from": "a"}])", "auvplan-route/1"), "$.format: expected"},
      // Edges before waypoints in the file, both wrong: the waypoint (checked first).
      {R"({"edges": [{"from": "a"}], "waypoints": [{"id": "a", "x": 0}], "format":
         "auvplan-mission/1", "vehicle": {"speed": 1}, "time_available": 1, "start": "a",
         "destination": "a"})",
       "$.waypoints[0].y: missing required key"},
      // The second error of an array is never the one reported.
      {mission(R"([{"id": "a", "x": 0, "y": 0}, 7, {"id": "b"}])", kEdges),
       "$.waypoints[1]: expected an object, got number"},
      // Scalars and nested arrays as elements; their index counts.
      {mission(kWaypoints, R"([{"from": "a", "to": "b"}, [1, [2]], "x"])"),
       "$.edges[1]: expected an object, got array"},
      // A key misplaced at the top level is rejected after the arrays were streamed.
      {mission(kWaypoints, kEdges).substr(0, mission(kWaypoints, kEdges).size() - 1) +
           R"(, "edge": []})",
       "$.edge: unknown key; did you mean \"edges\"?"},
      // Not the root's arrays: an "edges" key nested deeper is an unknown key, kept whole.
      {mission(kWaypoints, kEdges)
           .replace(mission(kWaypoints, kEdges).find("\"speed\""), 7, R"("edges": [1], "speed")"),
       "$.vehicle.edges: unknown key"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    const Outcome reference = from_dom(text, "t.json");
    EXPECT_NE(reference.message.find(expected), std::string::npos) << reference;
    EXPECT_EQ(outcome([&] { return mission_spec_from_text(text, "t.json"); }), reference);
    const TempFile file(text);
    Outcome streamed = outcome([&] { return read_mission_spec_file(file.path()); });
    EXPECT_EQ(streamed.source, file.path());
    EXPECT_EQ(streamed.path, reference.path);
    EXPECT_EQ(streamed.message.substr(file.path().size()), reference.message.substr(6));
  }
}

TEST(MissionStream, AGoodMissionStreamsToTheSameSpec) {
  const std::string text = mission(kWaypoints, kEdges);
  const Outcome reference = from_dom(text, "t.json");
  ASSERT_FALSE(reference.spec.empty()) << reference;
  EXPECT_EQ(outcome([&] { return mission_spec_from_text(text, "t.json"); }), reference);
  const TempFile file(text);
  EXPECT_EQ(outcome([&] { return read_mission_spec_file(file.path()); }).spec, reference.spec);
}

TEST(MissionStream, BlankAndMissingFiles) {
  const TempFile blank(std::string(3000, ' ') + "\n\t\r\n");
  try {
    (void)read_mission_spec_file(blank.path());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), blank.path() + ": empty file, expected a JSON document");
  }
  EXPECT_THROW((void)read_mission_spec_file(blank.path() + ".missing"), IoError);
  EXPECT_THROW((void)read_mission_spec_file(fs::temp_directory_path().string()), IoError);
}

std::string read_all(FileChunks& file) {
  std::string out;
  for (auto it = file.begin(); it != file.end(); ++it) out += *it;
  return out;
}

TEST(FileChunks, ReadsEveryByteAcrossChunkBoundaries) {
  const std::string text = "  \n{\"a\": [1, 2, 3]}\n";
  const TempFile file(text);
  for (std::size_t chunk : {1U, 2U, 3U, 7U, 64U}) {
    SCOPED_TRACE(chunk);
    FileChunks f(file.path(), chunk);
    EXPECT_FALSE(f.blank());
    EXPECT_EQ(read_all(f), text);  // blank() looked ahead and started again
  }
}

TEST(FileChunks, BlankLooksPastTheFirstChunk) {
  const TempFile spaces(std::string(10, ' '));
  FileChunks a(spaces.path(), 3);
  EXPECT_TRUE(a.blank());
  const TempFile late(std::string(10, ' ') + "x");
  FileChunks b(late.path(), 3);
  EXPECT_FALSE(b.blank());
  EXPECT_EQ(read_all(b), std::string(10, ' ') + "x");
  const TempFile empty("");
  FileChunks c(empty.path());
  EXPECT_TRUE(c.blank());
  EXPECT_EQ(read_all(c), "");
}

}  // namespace
}  // namespace auvplan
