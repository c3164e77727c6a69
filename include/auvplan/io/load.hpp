#pragma once
// Loads any supported problem file by its content: auvplan-mission/1 JSON, OPLib /
// TSPLIB-style OP, or the Tsiligirides / Chao text format.

#include <string>

#include "auvplan/model/mission.hpp"

namespace auvplan {

enum class ProblemFormat { MissionJson, Oplib, Tsiligirides };

/// Guesses the format from the first non-blank characters ('{' -> JSON; a "KEY :" header
/// -> OPLib; two numbers -> Tsiligirides).
ProblemFormat detect_format(const std::string& text);

Mission load_problem(const std::string& path);

struct EnvironmentReport;
/// load_problem that also hands back what the environment step did (edges removed by
/// no-go zones / bathymetry, unusable legs, the binding budget), for the terminal.
Mission load_problem(const std::string& path, EnvironmentReport& report);

}  // namespace auvplan
