#include "auvplan/io/load.hpp"

#include <cctype>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/oplib.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {

ProblemFormat detect_format(const std::string& text) {
  std::size_t i = 0;
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) return ProblemFormat::MissionJson;  // UTF-8 BOM
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])) != 0) ++i;
  // Anything JSON-looking goes to the JSON parser, whose message then says what is wrong.
  if (i < text.size() && (text[i] == '{' || text[i] == '[' || text[i] == '"')) {
    return ProblemFormat::MissionJson;
  }
  if (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i])) != 0) {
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
  const std::string text = read_text_file(path);
  const bool json_name = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  switch (json_name ? ProblemFormat::MissionJson : detect_format(text)) {
    case ProblemFormat::MissionJson: {
      MissionSpec spec = mission_spec_from_text(text, path);
      report = prepare_environment(spec);
      return Mission(std::move(spec));
    }
    case ProblemFormat::Oplib:
      return Mission(oplib_spec_from_text(text, path));
    case ProblemFormat::Tsiligirides:
      return Mission(tsiligirides_spec_from_text(text, path));
  }
  throw InternalError("load_problem: unhandled format");
}

}  // namespace auvplan
