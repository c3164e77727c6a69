// The whole load pipeline on a request body as the service runs it: auvplan-mission/1
// only, no environment section may name a file; reader, environment step, validation.
#include "auvplan/load/load.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  fuzz::expect_typed_errors([&] {
    load_problem_text(text, "fuzz.json",
                      LoadOptions{.mission_json_only = true, .refuse_files = true});
  });
  return 0;
}
