#include "auvplan/load/load.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <new>
#include <string_view>

#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/oplib.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Text in any format, parsed by its content (or as mission JSON when told). `mission_json`
// says whether it was, since only that format has environment sections.
MissionSpec spec_from_text(const std::string& text, const std::string& source,
                           const LoadOptions& options, bool& mission_json,
                           std::vector<std::string>& notes) {
  const ProblemFormat format =
      options.mission_json_only ? ProblemFormat::MissionJson : detect_format(text, source);
  mission_json = format == ProblemFormat::MissionJson;
  switch (format) {
    case ProblemFormat::MissionJson:
      return mission_spec_from_text(text, source, {options.refuse_files});
    case ProblemFormat::Oplib:
      return oplib_spec_from_text(text, source, &notes);
    case ProblemFormat::Tsiligirides:
      return tsiligirides_spec_from_text(text, source);
  }
  throw InternalError("load_problem: unhandled format");
}

// The environment step and the Mission: what every format shares after its reader.
Mission finish(MissionSpec spec, bool mission_json, std::vector<std::string> reader_notes,
               EnvironmentReport& report) {
  report = {};
  if (mission_json) report = prepare_environment(spec);
  report.notes.insert(report.notes.begin(), reader_notes.begin(), reader_notes.end());
  return Mission(std::move(spec));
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
    bool mission_json = ends_with(path, ".json");
    std::vector<std::string> notes;
    // A *.json file is streamed: no copy of its text, no DOM of its edges (docs/formats.md).
    // Another file is read whole, and its text released before the Mission is built (its
    // matrices are the other large allocation).
    MissionSpec spec = mission_json
                           ? read_mission_spec_file(path)
                           : spec_from_text(read_text_file(path), path, {}, mission_json, notes);
    waypoints = spec.waypoints.size();
    return finish(std::move(spec), mission_json, std::move(notes), report);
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

Mission load_problem_text(const std::string& text, const std::string& source,
                          const LoadOptions& options, EnvironmentReport* report) {
  bool mission_json = false;
  std::vector<std::string> notes;
  MissionSpec spec = spec_from_text(text, source, options, mission_json, notes);
  EnvironmentReport local;
  return finish(std::move(spec), mission_json, std::move(notes), report ? *report : local);
}

}  // namespace auvplan
