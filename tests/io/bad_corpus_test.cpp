// Every malformed mission in tests/data/bad/ is rejected with one InputError that names the
// file, the JSON path and the problem (tests/data/bad/expected.txt lists what to expect).

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

struct BadCase {
  std::string file;
  std::string path;  ///< "-": the message names no JSON path
  std::string substring;
};

std::vector<BadCase> load_manifest() {
  std::ifstream in(std::string(AUVPLAN_TEST_DATA) + "/bad/expected.txt");
  std::vector<BadCase> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    BadCase c;
    std::getline(fields, c.file, '\t');
    std::getline(fields, c.path, '\t');
    std::getline(fields, c.substring);
    cases.push_back(c);
  }
  return cases;
}

TEST(BadCorpus, ManifestIsLargeEnough) { EXPECT_GE(load_manifest().size(), 30U); }

TEST(BadCorpus, EveryFileIsAnInputErrorNamingFilePathAndProblem) {
  for (const auto& c : load_manifest()) {
    SCOPED_TRACE(c.file);
    const std::string file = std::string(AUVPLAN_TEST_DATA) + "/bad/" + c.file;
    try {
      (void)read_mission_json(file);
      ADD_FAILURE() << c.file << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(file + ": ", 0), 0U) << message;
      EXPECT_EQ(e.source(), file);
      if (c.path != "-") {
        EXPECT_EQ(e.path(), c.path) << message;
        EXPECT_NE(message.find(c.path + ": "), std::string::npos) << message;
      }
      EXPECT_NE(message.find(c.substring), std::string::npos)
          << "expected \"" << c.substring << "\" in: " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.file << ": not an InputError: " << e.what();
    }
  }
}

}  // namespace
}  // namespace auvplan
