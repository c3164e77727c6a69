// The Tsiligirides / Chao path-orienteering text format: "Tmax P" on the first line, then
// "x y score" per node; node 1 is the start, node 2 the end. Distances are the plain
// Euclidean ones (not rounded), so the mission keeps coordinates and no matrix.

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "auvplan/io/oplib.hpp"
#include "auvplan/model/errors.hpp"
#include "io/text_fields.hpp"

namespace auvplan {
namespace {

using text::parse_number;
using text::split_ws;

constexpr std::size_t kMaxNodes = kMaxWaypoints;

}  // namespace

MissionSpec tsiligirides_spec_from_text(const std::string& text, const std::string& source) {
  auto fail = [&](int line, const std::string& field, const std::string& problem) {
    throw InputError(source, line > 0 ? fmt::format("line {}: {}", line, field) : field, problem);
  };
  auto number = [&](int line, std::string_view tok, const std::string& field) {
    const auto v = parse_number(tok);
    if (!v) fail(line, field, fmt::format("expected a number, got \"{}\"", std::string(tok)));
    return *v;
  };
  auto coordinate = [&](int line, std::string_view tok, const std::string& field) {
    const double v = number(line, tok, field);
    if (const auto problem = text::coordinate_problem(v)) fail(line, field, *problem);
    return v;
  };

  MissionSpec spec;
  spec.source = source;
  // one_line: escapes bytes that are not UTF-8 (a file name may hold any), as JSON needs.
  spec.name = one_line(std::filesystem::path(source).stem().string());
  spec.speed = 1.0;
  spec.waypoints_path = "nodes";
  spec.edges_path = "edges";

  std::string_view rest(text);
  int line = 0;
  bool have_header = false;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line;
    const auto tokens = split_ws(raw);
    if (tokens.empty()) continue;
    if (!have_header) {
      if (tokens.size() != 2) {
        fail(line, "Tmax P",
             fmt::format("expected the budget and the number of paths, got {} values",
                         tokens.size()));
      }
      const double tmax = number(line, tokens[0], "Tmax");
      if (!(tmax > 0.0)) fail(line, "Tmax", fmt::format("must be > 0, got {}", tmax));
      const double paths = number(line, tokens[1], "P");
      if (paths != 1.0) {
        fail(line, "P",
             fmt::format("only single-path instances (P = 1) are supported, got {}",
                         std::string(tokens[1])));
      }
      spec.time_available = tmax;
      have_header = true;
      continue;
    }
    if (tokens.size() != 3) {
      fail(line, "x y score", fmt::format("expected 3 values, got {}", tokens.size()));
    }
    if (spec.waypoints.size() == kMaxNodes) {
      fail(line, "x y score", fmt::format("more than {} nodes", kMaxNodes));
    }
    WaypointSpec w;
    w.id = std::to_string(spec.waypoints.size() + 1);
    w.numeric_id = true;
    w.x = coordinate(line, tokens[0], "x");
    w.y = coordinate(line, tokens[1], "y");
    const double score = number(line, tokens[2], "score");
    if (!(score >= 0.0 && score <= kMaxTaskWeight)) {
      fail(line, "score", fmt::format("must be in [0, {:g}], got {}", kMaxTaskWeight, score));
    }
    if (score > 0.0) w.task = TaskSpec{"", score, 1.0, 0.0};
    spec.waypoints.push_back(std::move(w));
  }
  if (!have_header) fail(0, "Tmax P", "missing (the file is empty)");
  if (spec.waypoints.size() < 2) {
    fail(0, "x y score",
         fmt::format("expected at least 2 nodes (start and end), got {}", spec.waypoints.size()));
  }
  spec.start = "1";
  spec.destination = "2";
  const std::size_t n = spec.waypoints.size();
  spec.edges.reserve(n * (n - 1) / 2);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      spec.edges.push_back({spec.waypoints[i].id, spec.waypoints[j].id, std::nullopt});
    }
  }
  return spec;
}

}  // namespace auvplan
