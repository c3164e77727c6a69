// Tsiligirides / Chao text through the load pipeline. The format is guessed from the text
// (load.hpp, detect_format); inputs it would read as JSON or OPLib are left to those
// harnesses, so that the time goes to this reader.
#include "auvplan/load/load.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auvplan;
  const std::string text = fuzz::as_text(data, size);
  if (detect_format(text, "fuzz.txt") != ProblemFormat::Tsiligirides) return 0;
  fuzz::expect_typed_errors([&] { load_problem_text(text, "fuzz.txt"); });
  return 0;
}
