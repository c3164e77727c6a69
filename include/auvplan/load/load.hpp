#pragma once
// The one load pipeline, for files and for text (the CLI, the benchmark runner, the
// service): read any supported format (auvplan-mission/1 JSON, OPLib / TSPLIB-style OP,
// Tsiligirides / Chao text) into a spec with src/io, run the environment step (src/env),
// build the validated Mission.

#include <cstddef>
#include <string>

#include "auvplan/env/prepare.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan {

/// The largest OPLib/TSPLIB or Tsiligirides text the pipeline reads (64 MiB; the largest
/// benchmark instances are under 1 MB). A regular file beyond it is refused from its first
/// bytes, before it is read (InputError naming the file and the limit); JSON missions have
/// no such limit of their own (they are streamed; read_text_file's applies to pipes).
inline constexpr std::size_t kMaxTextProblemBytes = std::size_t{64} << 20;

enum class ProblemFormat { MissionJson, Oplib, Tsiligirides };

/// The format of a file not named *.json: OPLib when `path` ends in .oplib, .op or .tsp,
/// else guessed from the first non-blank characters ('{', '[' or '"' -> JSON; a word that
/// is not a number, as a "KEY :" header -> OPLib; anything else -> Tsiligirides).
ProblemFormat detect_format(const std::string& text, const std::string& path = "");

struct LoadOptions {
  /// Read the text as auvplan-mission/1 JSON whatever it looks like (a request body).
  bool mission_json_only = false;
  /// Refuse environment sections that name a file: a server must not open paths its
  /// clients choose (InputError at the "file" key).
  bool refuse_files = false;
};

/// Loads the file at `path` (a *.json file is streamed, never held whole). IoError naming
/// the file when it cannot be read or the machine lacks the memory for it.
Mission load_problem(const std::string& path);

/// load_problem that also hands back what the readers and the environment step noted
/// (header keywords skipped, edges removed by no-go zones / bathymetry, unusable legs, the
/// binding budget), for the terminal.
Mission load_problem(const std::string& path, EnvironmentReport& report);

/// The same pipeline on text already in memory; `source` names it in errors.
Mission load_problem_text(const std::string& text, const std::string& source,
                          const LoadOptions& options = {}, EnvironmentReport* report = nullptr);

}  // namespace auvplan
