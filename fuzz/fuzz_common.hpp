#pragma once
// What every harness shares: the input as text, and the library's typed errors taken as
// the expected outcome of a malformed input. Any other exception escapes
// LLVMFuzzerTestOneInput, which libFuzzer reports as a crash (a finding), like a
// sanitizer report.

#include <cstddef>
#include <cstdint>
#include <string>

#include "auvplan/model/errors.hpp"

namespace auvplan::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

template <class F>
void expect_typed_errors(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const IoError&) {
  }
}

}  // namespace auvplan::fuzz
