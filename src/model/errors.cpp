#include "auvplan/model/errors.hpp"

#include <fmt/format.h>

namespace auvplan {
namespace {

std::string compose(const std::string& source, const std::string& path,
                    const std::string& problem) {
  std::string out;
  if (!source.empty()) out += source + ": ";
  if (!path.empty()) out += path + ": ";
  return one_line(out + problem);
}

// Length of the valid UTF-8 sequence starting at text[i] (a byte >= 0x80), 0 if invalid.
std::size_t utf8_sequence_length(const std::string& text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  std::size_t len = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    len = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    len = 3;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    len = 4;
  } else {
    return 0;
  }
  if (i + len > text.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return 0;
  }
  return len;
}

}  // namespace

std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x80) {
      // Keep valid UTF-8 (ids may be "Bøje-1"); escape stray bytes from binary garbage.
      const std::size_t len = utf8_sequence_length(text, i);
      if (len == 0) {
        out += fmt::format("\\x{:02x}", u);
      } else {
        out.append(text, i, len);
        i += len - 1;
      }
    } else if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += fmt::format("\\x{:02x}", u);
    }
  }
  return out;
}

InputError::InputError(std::string source, std::string path, const std::string& problem)
    : Error(compose(source, path, problem)), source_(std::move(source)), path_(std::move(path)) {}

PlannerOptionError::PlannerOptionError(std::string planner, std::string key, std::string problem)
    : InputError("",
                 key.empty() ? "--planner" : fmt::format("--param {} (planner {})", key, planner),
                 problem),
      planner_(std::move(planner)),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

}  // namespace auvplan
