#include "auvplan/io/load.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <new>
#include <string_view>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/oplib.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

// A file not named *.json, read whole and parsed by its content. The text is released
// before the Mission is built (its matrices are the other large allocation).
MissionSpec spec_by_content(const std::string& path, bool& mission_json) {
  const std::string text = read_text_file(path);
  switch (detect_format(text, path)) {
    case ProblemFormat::MissionJson:
      mission_json = true;
      return mission_spec_from_text(text, path);
    case ProblemFormat::Oplib:
      return oplib_spec_from_text(text, path);
    case ProblemFormat::Tsiligirides:
      return tsiligirides_spec_from_text(text, path);
  }
  throw InternalError("load_problem: unhandled format");
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

ProblemFormat detect_format(const std::string& text, const std::string& path) {
  // A TSPLIB name settles it, so that a damaged or empty file gets the OPLib reader's message.
  for (const std::string_view ext : {".oplib", ".op", ".tsp"}) {
    if (ends_with(path, ext)) return ProblemFormat::Oplib;
  }
  std::size_t i = 0;
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) return ProblemFormat::MissionJson;  // UTF-8 BOM
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])) != 0) ++i;
  // Anything JSON-looking goes to the JSON parser, whose message then says what is wrong.
  if (i < text.size() && (text[i] == '{' || text[i] == '[' || text[i] == '"')) {
    return ProblemFormat::MissionJson;
  }
  // "inf 1" is a (bad) Tsiligirides header, not a TSPLIB keyword.
  std::size_t end = i;
  while (end < text.size() && std::isspace(static_cast<unsigned char>(text[end])) == 0) ++end;
  const std::string first = text.substr(i, end - i);
  char* stop = nullptr;
  (void)std::strtod(first.c_str(), &stop);
  const bool number = !first.empty() && stop == first.c_str() + first.size();
  if (!number && i < text.size() && std::isalpha(static_cast<unsigned char>(text[i])) != 0) {
    return ProblemFormat::Oplib;
  }
  return ProblemFormat::Tsiligirides;
}

Mission load_problem(const std::string& path) {
  EnvironmentReport report;
  return load_problem(path, report);
}

Mission load_problem(const std::string& path, EnvironmentReport& report) {
  report = {};
  std::size_t waypoints = 0;
  try {
    const bool json_name = ends_with(path, ".json");
    bool mission_json = json_name;
    // A *.json file is streamed: no copy of its text, no DOM of its edges (docs/formats.md).
    MissionSpec spec =
        json_name ? read_mission_spec_file(path) : spec_by_content(path, mission_json);
    waypoints = spec.waypoints.size();
    if (mission_json) report = prepare_environment(spec);
    return Mission(std::move(spec));
  } catch (const std::bad_alloc&) {
    // The machine, not the file, is short: an IoError that names the file and the need.
    const double n = static_cast<double>(waypoints);
    throw IoError(waypoints == 0
                      ? fmt::format("{}: not enough memory to read it", path)
                      : fmt::format("{}: not enough memory to load it ({} waypoints: the "
                                    "mission's matrices alone take {:.0f} MB)",
                                    path, waypoints, kMatrixBytesPerPair * n * n / 1e6));
  }
}

}  // namespace auvplan
