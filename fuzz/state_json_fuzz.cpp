// The auvplan-state/1 reader. A state it accepts must also read back from its own
// document (state_to_json): a state the writer cannot round-trip is a finding too.
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  fuzz::expect_typed_errors([&] {
    const MissionState state = state_from_json(parse_json_text(text, "fuzz.json"), "fuzz.json");
    const nlohmann::json written = state_to_json(state);
    try {
      state_from_json(written, "round-trip");
    } catch (const InputError& e) {
      std::fprintf(stderr, "state_to_json wrote a document state_from_json refuses: %s\n%s\n",
                   e.what(), written.dump().c_str());
      std::abort();
    }
  });
  return 0;
}
