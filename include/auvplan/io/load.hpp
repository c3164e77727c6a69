#pragma once
// Loads any supported problem file by its content: auvplan-mission/1 JSON, OPLib /
// TSPLIB-style OP, or the Tsiligirides / Chao text format.

#include <string>

#include "auvplan/model/mission.hpp"

namespace auvplan {

enum class ProblemFormat { MissionJson, Oplib, Tsiligirides };

/// The format of a file not named *.json: OPLib when `path` ends in .oplib, .op or .tsp,
/// else guessed from the first non-blank characters ('{', '[' or '"' -> JSON; a word that
/// is not a number, as a "KEY :" header -> OPLib; anything else -> Tsiligirides).
ProblemFormat detect_format(const std::string& text, const std::string& path = "");

Mission load_problem(const std::string& path);

struct EnvironmentReport;
/// load_problem that also hands back what the environment step did (edges removed by
/// no-go zones / bathymetry, unusable legs, the binding budget), for the terminal.
Mission load_problem(const std::string& path, EnvironmentReport& report);

}  // namespace auvplan
