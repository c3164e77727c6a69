// OPLib / TSPLIB-style OP text through the load pipeline (a source named *.oplib is read
// as OPLib whatever it holds), environment step and validation included.
#include "auvplan/load/load.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  fuzz::expect_typed_errors([&] {
    EnvironmentReport report;
    load_problem_text(text, "fuzz.oplib", {}, &report);
  });
  return 0;
}
