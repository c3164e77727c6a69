// No input crashes or escapes as anything but an InputError: every truncation of a good
// mission, random byte corruptions, and odd but valid documents.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

std::string small_text() {
  return read_text_file(std::string(AUVPLAN_TEST_DATA) + "/good/small.json");
}

// Parses and validates `text`; "" when accepted, else the InputError's message.
std::string outcome(const std::string& text) {
  try {
    const Mission m(mission_spec_from_text(text, "fuzz.json"));
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(Robustness, EveryTruncationIsAnInputErrorNamingTheSource) {
  const std::string text = small_text();
  ASSERT_EQ(outcome(text), "");
  // The document ends at its final '}'; anything shorter than that is incomplete.
  const std::size_t end = text.rfind('}');
  for (std::size_t n = 0; n < end; ++n) {
    const std::string message = outcome(text.substr(0, n));
    ASSERT_EQ(message.rfind("fuzz.json: ", 0), 0U) << "prefix of " << n << " bytes: " << message;
  }
}

RC_GTEST_PROP(Robustness, CorruptedBytesAreAcceptedOrInputErrors,
              (std::size_t position, unsigned char byte)) {
  std::string text = small_text();
  text[position % text.size()] = static_cast<char>(byte);
  try {
    const Mission m(mission_spec_from_text(text, "fuzz.json"));
    RC_ASSERT(m.size() >= 1U);
  } catch (const InputError& e) {
    const std::string message = e.what();
    RC_ASSERT(message.rfind("fuzz.json: ", 0) == 0U);
    RC_ASSERT(message.find('\n') == std::string::npos);
  }
}

TEST(Robustness, OddButValidDocumentsAreAccepted) {
  // Unicode ids, keys in any order, whitespace everywhere, an explicit null task.
  const std::string text = R"(  {"edges": [{"task": null, "to": "Bøje-2", "from": "Bøje-1"}],
     "waypoints": [{"y": 0, "x": 0, "id": "Bøje-1"}, {"id": "Bøje-2", "x": 1e3, "y": -0.0}],
     "destination": "Bøje-2", "start": "Bøje-1", "time_available": 1E4,
     "vehicle": {"speed": 1.5}, "format": "auvplan-mission/1"}  )";
  ASSERT_EQ(outcome(text), "");
  const Mission m(mission_spec_from_text(text, "ok.json"));
  EXPECT_EQ(m.find("Bøje-2"), 1);
  EXPECT_FALSE(m.edge(0).has_task);
}

TEST(Robustness, Utf8IsKeptAndStrayBytesAreEscapedInMessages) {
  EXPECT_EQ(outcome(R"({"format": "auvplan-mission/1", "vehicle": {"speed": 1},
      "time_available": 1, "start": "Bøje", "destination": "x",
      "waypoints": [{"id": "x", "x": 0, "y": 0}], "edges": []})"),
            R"(fuzz.json: $.edges: a mission needs at least one edge (no route is possible))");
  EXPECT_EQ(one_line("Bøje\n\x01\xff"), "Bøje\\n\\x01\\xff");
}

TEST(Robustness, TrailingGarbageAfterTheDocumentIsRejected) {
  EXPECT_NE(outcome(small_text() + "\n{}").find("invalid JSON"), std::string::npos);
}

}  // namespace
}  // namespace auvplan
