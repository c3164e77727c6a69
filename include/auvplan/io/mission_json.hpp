#pragma once
// The auvplan-mission/1 JSON format (docs/formats.md).

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

inline constexpr const char* kMissionFormat = "auvplan-mission/1";

struct MissionReadOptions {
  /// Refuse environment sections that name a file (InputError at the "file" key): a server
  /// must not open paths its clients choose.
  bool refuse_files = false;
};

/// Parses and type-checks a mission document, its environment sections included (into
/// MissionSpec::environment); `source` names it in errors. Unknown keys, wrong types and
/// missing keys are InputErrors with the JSON path.
MissionSpec mission_spec_from_json(const nlohmann::json& doc, const std::string& source,
                                   const MissionReadOptions& options = {});

/// Parses JSON text (syntax errors become InputErrors with line/column).
nlohmann::json parse_json_text(const std::string& text, const std::string& source);

/// Parses JSON text into a spec (no validation beyond types and keys). Streams: the
/// waypoints and edges are converted one by one, never held as a DOM of the document.
MissionSpec mission_spec_from_text(const std::string& text, const std::string& source,
                                   const MissionReadOptions& options = {});

/// Reads and parses a mission file into a spec, streaming from the file (a regular file is
/// read in 1 MiB chunks, never whole); the same errors as mission_spec_from_text.
MissionSpec read_mission_spec_file(const std::string& path, const MissionReadOptions& options = {});

/// Reads, parses and validates a mission file (no environment step: see load_problem).
Mission read_mission_json(const std::string& path);

/// The spec as an auvplan-mission/1 document (round-trips through mission_spec_from_json).
nlohmann::json mission_spec_to_json(const MissionSpec& spec);

}  // namespace auvplan
