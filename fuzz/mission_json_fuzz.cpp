// The auvplan-mission/1 reader on text: the streaming reader and the DOM one (parse, then
// mission_spec_from_json). Environment sections that name a file are refused, so an input
// never makes the harness open a path it names.
#include <nlohmann/json.hpp>

#include "auvplan/io/mission_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  const MissionReadOptions options{.refuse_files = true};
  fuzz::expect_typed_errors([&] { mission_spec_from_text(text, "fuzz.json", options); });
  fuzz::expect_typed_errors(
      [&] { mission_spec_from_json(parse_json_text(text, "fuzz.json"), "fuzz.json", options); });
  return 0;
}
