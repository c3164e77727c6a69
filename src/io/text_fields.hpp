#pragma once
// Whitespace-separated text fields, shared by the plain-text benchmark readers (OPLib,
// Tsiligirides). Internal to src/io.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace auvplan::text {

/// A whole token as a finite double (from_chars: locale-independent), else nullopt.
std::optional<double> parse_number(std::string_view s);
/// A whole token as a 64-bit integer, else nullopt.
std::optional<std::int64_t> parse_integer(std::string_view s);
/// Coordinates at most this large in size, so that no distance overflows (the Mission would
/// then name an edge, not the line of the file).
inline constexpr double kMaxCoordinate = 1e15;
/// What is wrong with coordinate `v`, or nullopt when it is within kMaxCoordinate.
std::optional<std::string> coordinate_problem(double v);
/// `s` without leading/trailing blanks.
std::string_view trim(std::string_view s);
/// The whitespace-separated tokens of `s` (views into it).
std::vector<std::string_view> split_ws(std::string_view s);

}  // namespace auvplan::text
