#include "auvplan/load/load.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <optional>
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

// Enough of a file's start for detect_format, which looks at the first word only.
constexpr std::size_t kPeekBytes = std::size_t{64} << 10;

const char* format_name(ProblemFormat format) {
  return format == ProblemFormat::Oplib ? "an OPLib/TSPLIB file" : "a Tsiligirides file";
}

InputError too_large(const std::string& source, ProblemFormat format, std::uintmax_t bytes) {
  return InputError(source, "",
                    fmt::format("{} of {} bytes is larger than the limit of {} MiB for that "
                                "format (docs/formats.md)",
                                format_name(format), bytes, kMaxTextProblemBytes >> 20));
}

// The size and first bytes of a regular file, read without blocking; nullopt for anything
// else (a FIFO, a terminal, a file that cannot be opened: read_text_file says why).
struct FileStart {
  std::uintmax_t size = 0;
  std::string head;
};
std::optional<FileStart> regular_file_start(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  std::optional<FileStart> out;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    out.emplace();
    out->size = static_cast<std::uintmax_t>(st.st_size);
    out->head.resize(kPeekBytes);
    std::size_t got = 0;
    while (got < kPeekBytes) {
      const ssize_t n = ::read(fd, out->head.data() + got, kPeekBytes - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    out->head.resize(got);
  }
  ::close(fd);
  return out;
}

// Text in any format, parsed by its content (or as mission JSON when told). `mission_json`
// says whether it was, since only that format has environment sections.
MissionSpec spec_from_text(const std::string& text, const std::string& source,
                           const LoadOptions& options, bool& mission_json,
                           std::vector<std::string>& notes) {
  const ProblemFormat format =
      options.mission_json_only ? ProblemFormat::MissionJson : detect_format(text, source);
  mission_json = format == ProblemFormat::MissionJson;
  if (!mission_json && text.size() > kMaxTextProblemBytes) {
    throw too_large(source, format, text.size());
  }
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

// A file not named *.json. A regular file beyond the text formats' limit is refused from
// its first bytes unless they are JSON, which is then streamed like a *.json file; anything
// smaller, or a pipe (whose size is unknown), is read whole up to read_text_file's limit.
MissionSpec spec_from_file(const std::string& path, bool& mission_json,
                           std::vector<std::string>& notes) {
  if (const auto start = regular_file_start(path); start && start->size > kMaxTextProblemBytes) {
    const ProblemFormat format = detect_format(start->head, path);
    if (format != ProblemFormat::MissionJson) throw too_large(path, format, start->size);
    mission_json = true;
    return read_mission_spec_file(path);
  }
  return spec_from_text(read_text_file(path), path, {}, mission_json, notes);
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
    MissionSpec spec =
        mission_json ? read_mission_spec_file(path) : spec_from_file(path, mission_json, notes);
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
