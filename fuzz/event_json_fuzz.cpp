// The event reader of the service (src/io/event_json.cpp): one event object.
#include <nlohmann/json.hpp>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  fuzz::expect_typed_errors(
      [&] { event_from_json(parse_json_text(text, "fuzz.json"), "fuzz.json"); });
  return 0;
}
