#include "auvplan/scenario/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"

namespace auvplan {
namespace {

constexpr const char* kSource = "scenario";

// Independent streams, so that e.g. changing the edge count leaves the positions alone.
constexpr std::uint64_t kPositionStream = 0;
constexpr std::uint64_t kGraphStream = 1;
constexpr std::uint64_t kTaskStream = 2;

[[noreturn]] void fail(const std::string& option, const std::string& problem) {
  throw InputError(kSource, option, problem);
}

std::int64_t pair_count(std::int64_t n) { return n * (n - 1) / 2; }

// Rounded so that the mission file reads well; the rounding is part of the generator's
// definition (same seed, same bytes).
// Dividing by the integer scale (not multiplying by 0.1) gives the double nearest to the
// decimal, so the file shows 1234.5, not 1234.5000000000002.
double round_to(double v, double scale) { return std::round(v * scale) / scale; }

double draw_coordinate(Rng& rng, Topology topology, double side, double sigma_fraction) {
  if (topology == Topology::Uniform || side == 0.0) return round_to(rng.uniform(0.0, side), 10.0);
  // Redrawn rather than clipped: clipping would pile waypoints on the walls and corners of
  // the box (several at the same point, with zero-length edges between them).
  for (;;) {
    const double v = rng.normal(0.5 * side, sigma_fraction * side);
    if (v >= 0.0 && v <= side) return round_to(v, 10.0);
  }
}

TaskSpec draw_task(Rng& rng, const TaskDistribution& d, std::string id) {
  TaskSpec t;
  t.id = std::move(id);
  t.priority = static_cast<double>(rng.between(d.priority_min, d.priority_max));
  const double risk = round_to(rng.uniform(d.risk_min, d.risk_max), 100.0);
  t.risk = std::clamp(risk, d.risk_min, d.risk_max);
  t.duration = static_cast<double>(rng.between(d.duration_min, d.duration_max));
  return t;
}

// Which of the n(n-1)/2 pairs become edges: a random spanning tree keeps the graph
// connected, the other edges are drawn uniformly among the remaining pairs. Returns one
// flag per pair (i < j) in row-major upper-triangle order.
std::vector<std::uint8_t> choose_edges(std::int64_t n, std::int64_t m, Rng& rng) {
  const auto un = static_cast<std::size_t>(n);
  auto pair_index = [un](std::size_t i, std::size_t j) {  // i < j
    return i * un - i * (i + 1) / 2 + (j - i - 1);
  };
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(pair_count(n)), 0);

  // Random recursive tree over a random order of the waypoints.
  std::vector<std::size_t> order(un);
  for (std::size_t i = 0; i < un; ++i) order[i] = i;
  rng.shuffle(std::span<std::size_t>(order));
  for (std::size_t k = 1; k < un; ++k) {
    const std::size_t a = order[k];
    const std::size_t b = order[rng.below(k)];
    keep[pair_index(std::min(a, b), std::max(a, b))] = 1;
  }

  std::vector<std::uint32_t> rest;
  rest.reserve(keep.size() - (un - 1));
  for (std::size_t p = 0; p < keep.size(); ++p) {
    if (keep[p] == 0) rest.push_back(static_cast<std::uint32_t>(p));
  }
  const std::size_t wanted = static_cast<std::size_t>(m) - (un - 1);
  // Partial Fisher-Yates over whichever set is smaller: the pairs added or the pairs left out.
  const bool pick_added = wanted <= rest.size() - wanted;
  const std::size_t picks = pick_added ? wanted : rest.size() - wanted;
  for (std::size_t i = 0; i < picks; ++i) {
    const std::size_t j = i + rng.below(rest.size() - i);
    std::swap(rest[i], rest[j]);
  }
  if (pick_added) {
    for (std::size_t i = 0; i < picks; ++i) keep[rest[i]] = 1;
  } else {
    for (std::size_t i = picks; i < rest.size(); ++i) keep[rest[i]] = 1;
  }
  return keep;
}

const char* topology_name(Topology t) { return t == Topology::Uniform ? "uniform" : "gaussian"; }

}  // namespace

ScenarioSpec scenario_preset(std::string_view name) {
  ScenarioSpec s;
  if (name == "G1") {
    s.name = "G1";
    s.waypoints = 50;
    s.edges = 1197;
  } else if (name == "G2") {
    s.name = "G2";
    s.waypoints = 100;
    s.edges = 4886;
  } else if (name == "montecarlo") {
    // The paper gives only the node count, the Gaussian topology and the time; the edge
    // density is G1's (1197 of 1225 pairs), i.e. 186 of the 190 pairs.
    s.name = "montecarlo";
    s.waypoints = 20;
    s.edges = 186;
    s.topology = Topology::Gaussian;
    s.time_available = 30600;
  } else {
    std::string known;
    for (const auto& n : scenario_preset_names()) known += (known.empty() ? "" : ", ") + n;
    fail("--preset", fmt::format("unknown preset \"{}\"; expected one of: {}", name, known));
  }
  return s;
}

std::vector<std::string> scenario_preset_names() { return {"G1", "G2", "montecarlo"}; }

void check_scenario(const ScenarioSpec& s) {
  const std::int64_t n = s.waypoints;
  const std::int64_t min_n = s.closed_tour ? 3 : 2;
  if (n < min_n || n > kMaxScenarioWaypoints) {
    fail("--waypoints", fmt::format("must be in [{}, {}]{}, got {}", min_n, kMaxScenarioWaypoints,
                                    s.closed_tour ? " for a closed tour" : "", n));
  }
  if (s.edges != -1 && (s.edges < n - 1 || s.edges > pair_count(n))) {
    fail("--edges",
         fmt::format("{} waypoints need between {} (connected) and {} (complete) edges, got {}", n,
                     n - 1, pair_count(n), s.edges));
  }
  auto finite_positive = [](double v, const char* option) {
    if (!std::isfinite(v) || !(v > 0.0)) fail(option, fmt::format("must be > 0, got {}", v));
  };
  auto finite_nonnegative = [](double v, const char* option) {
    if (!std::isfinite(v) || v < 0.0) fail(option, fmt::format("must be >= 0, got {}", v));
  };
  finite_positive(s.speed, "--speed");
  finite_positive(s.time_available, "--time-available");
  finite_positive(s.box_x, "--box-x");
  finite_positive(s.box_y, "--box-y");
  finite_nonnegative(s.box_depth, "--box-depth");
  finite_positive(s.gaussian_sigma, "--sigma");
  // Positions outside the box are redrawn; at 10 box sides about 4 % of draws land inside,
  // at 1e308 none did (the generator never finished).
  if (s.gaussian_sigma > 10.0) {
    fail("--sigma", fmt::format("must be at most 10 (box sides), got {}", s.gaussian_sigma));
  }
  const TaskDistribution& d = s.tasks;
  if (d.priority_min < 0 || d.priority_min > d.priority_max) {
    fail("--priority",
         fmt::format("needs 0 <= min <= max, got [{}, {}]", d.priority_min, d.priority_max));
  }
  if (!std::isfinite(d.risk_min) || !std::isfinite(d.risk_max) || d.risk_min < 0.01 ||
      d.risk_max > 100.0 || d.risk_min > d.risk_max) {
    fail("--risk", fmt::format("needs 0.01 <= min <= max <= 100 (percent), got [{}, {}]",
                               d.risk_min, d.risk_max));
  }
  if (d.duration_min < 0 || d.duration_min > d.duration_max) {
    fail("--duration", fmt::format("needs 0 <= min <= max seconds, got [{}, {}]", d.duration_min,
                                   d.duration_max));
  }
}

MissionSpec generate_scenario(const ScenarioSpec& s) {
  check_scenario(s);
  const std::int64_t n = s.waypoints;
  const std::int64_t m = s.edges == -1 ? pair_count(n) : s.edges;
  const auto un = static_cast<std::size_t>(n);

  MissionSpec spec;
  spec.source = "<generated>";
  spec.name = s.name;
  spec.description = fmt::format(
      "auvplan generate: {} waypoints ({}), {} edges, tasks on {}, seed {}; box {} x {} x {} m", n,
      topology_name(s.topology), m, s.placement == TaskPlacement::Edges ? "edges" : "waypoints",
      s.seed, s.box_x, s.box_y, s.box_depth);
  spec.speed = s.speed;
  spec.time_available = s.time_available;
  spec.allow_transit = s.allow_transit;

  Rng positions = Rng::stream(s.seed, kPositionStream);
  spec.waypoints.resize(un);
  for (std::size_t i = 0; i < un; ++i) {
    WaypointSpec& w = spec.waypoints[i];
    w.id = std::to_string(i + 1);
    w.numeric_id = true;
    w.x = draw_coordinate(positions, s.topology, s.box_x, s.gaussian_sigma);
    w.y = draw_coordinate(positions, s.topology, s.box_y, s.gaussian_sigma);
    w.z = draw_coordinate(positions, s.topology, s.box_depth, s.gaussian_sigma);
  }

  spec.start = spec.waypoints.front().id;
  spec.destination = s.closed_tour ? spec.start : spec.waypoints.back().id;

  Rng graph = Rng::stream(s.seed, kGraphStream);
  const std::vector<std::uint8_t> keep = choose_edges(n, m, graph);

  Rng tasks = Rng::stream(s.seed, kTaskStream);
  spec.edges.reserve(static_cast<std::size_t>(m));
  std::size_t p = 0;
  for (std::size_t i = 0; i < un; ++i) {
    for (std::size_t j = i + 1; j < un; ++j, ++p) {
      if (keep[p] == 0) continue;
      EdgeSpec e;
      e.from = spec.waypoints[i].id;
      e.to = spec.waypoints[j].id;
      if (s.placement == TaskPlacement::Edges) {
        e.task = draw_task(tasks, s.tasks, fmt::format("survey-{}-{}", e.from, e.to));
      }
      spec.edges.push_back(std::move(e));
    }
  }
  if (s.placement == TaskPlacement::Waypoints) {
    for (auto& w : spec.waypoints) {
      if (w.id == spec.start || w.id == spec.destination) continue;
      w.task = draw_task(tasks, s.tasks, "task-" + w.id);
    }
  }
  return spec;
}

ScenarioSpec demo_scenario() {
  ScenarioSpec s = scenario_preset("G1");
  s.name = "demo-G1";
  s.seed = 20260;  // fixed: the demo is the same on every machine
  return s;
}

}  // namespace auvplan
