#include "auvplan/eval/validator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <utility>

namespace auvplan {
namespace {

// Recomputes the transit time of leg u->v from the spec alone (coordinates or the given
// matrices), not from the Mission's precomputed matrices.
double spec_transit_time(const MissionSpec& spec, std::size_t u, std::size_t v) {
  const std::size_t n = spec.waypoints.size();
  if (spec.transit_time_matrix) return (*spec.transit_time_matrix)[u * n + v];
  double d = 0.0;
  if (spec.distance_matrix) {
    d = (*spec.distance_matrix)[u * n + v];
  } else {
    const auto& p = spec.waypoints[u];
    const auto& q = spec.waypoints[v];
    d = std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) +
                  (q.z - p.z) * (q.z - p.z));
  }
  return d / spec.speed;
}

}  // namespace

bool ValidationReport::violates(Criterion c) const noexcept {
  for (const auto& v : violations) {
    if (v.criterion == c) return true;
  }
  return false;
}

std::string ValidationReport::summary() const {
  if (ok()) return "ok";
  std::string out;
  for (const auto& v : violations) out += (out.empty() ? "" : "; ") + v.message;
  return out;
}

const char* to_string(Criterion c) noexcept {
  switch (c) {
    case Criterion::Empty:
      return "empty";
    case Criterion::WrongStart:
      return "wrong-start";
    case Criterion::WrongEnd:
      return "wrong-end";
    case Criterion::UnknownWaypoint:
      return "unknown-waypoint";
    case Criterion::MissingEdge:
      return "missing-edge";
    case Criterion::RepeatedNode:
      return "repeated-node";
    case Criterion::RepeatedEdge:
      return "repeated-edge";
    case Criterion::TransitNotAllowed:
      return "transit-not-allowed";
    case Criterion::OverTime:
      return "over-time";
  }
  return "?";
}

ValidationReport validate(const Mission& mission, const Route& route) {
  ValidationReport report;
  const MissionSpec& spec = mission.spec();
  const auto n = static_cast<NodeIndex>(spec.waypoints.size());
  auto add = [&](Criterion c, std::string message) {
    report.violations.push_back({c, std::move(message)});
  };
  auto id = [&](NodeIndex i) -> std::string {
    return (i >= 0 && i < n) ? spec.waypoints[static_cast<std::size_t>(i)].id
                             : fmt::format("#{}", i);
  };

  const auto& nodes = route.nodes;
  if (nodes.size() < 2) {
    add(Criterion::Empty, fmt::format("a route needs at least 2 waypoints, got {}", nodes.size()));
    if (nodes.empty()) return report;
  }
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k] < 0 || nodes[k] >= n) {
      add(Criterion::UnknownWaypoint,
          fmt::format("waypoint index {} at position {} is not in the mission", nodes[k], k));
      return report;
    }
  }
  const NodeIndex start = mission.find(spec.start);
  const NodeIndex dest = mission.find(spec.destination);
  if (nodes.front() != start) {
    add(Criterion::WrongStart,
        fmt::format("starts at \"{}\", not at the start \"{}\"", id(nodes.front()), spec.start));
  }
  if (nodes.back() != dest) {
    add(Criterion::WrongEnd, fmt::format("ends at \"{}\", not at the destination \"{}\"",
                                         id(nodes.back()), spec.destination));
  }
  if (!route.transit.empty() && route.transit.size() != route.legs()) {
    add(Criterion::TransitNotAllowed,
        fmt::format("{} transit flags for {} legs", route.transit.size(), route.legs()));
  }

  // A waypoint may appear once, except a closed tour's final return to its start.
  std::set<NodeIndex> seen;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const bool closing =
        k + 1 == nodes.size() && k > 0 && nodes[k] == nodes.front() && start == dest;
    if (closing) continue;
    if (!seen.insert(nodes[k]).second) {
      add(Criterion::RepeatedNode,
          fmt::format("waypoint \"{}\" visited more than once (position {})", id(nodes[k]), k));
    }
  }

  std::set<std::pair<NodeIndex, NodeIndex>> used;
  double time = 0.0;
  double weight = 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const auto u = static_cast<std::size_t>(nodes[k]);
    const bool closing = k + 1 == nodes.size() && k > 0 && nodes[k] == nodes.front();
    if (!closing && spec.waypoints[u].task) {
      time += spec.waypoints[u].task->duration;
      weight += spec.waypoints[u].task->priority / spec.waypoints[u].task->risk;
    }
    if (k == 0) continue;
    const auto h = static_cast<std::size_t>(nodes[k - 1]);
    const EdgeIndex e = mission.edge_index(nodes[k - 1], nodes[k]);
    const double transit = e == kNoEdge ? kInfinity : spec_transit_time(spec, h, u);
    if (e == kNoEdge || !std::isfinite(transit)) {
      add(Criterion::MissingEdge, fmt::format("no usable edge \"{}\"-\"{}\" (leg {})",
                                              id(nodes[k - 1]), id(nodes[k]), k - 1));
      time = kInfinity;
      continue;
    }
    if (!used.insert({std::min(nodes[k - 1], nodes[k]), std::max(nodes[k - 1], nodes[k])}).second) {
      add(Criterion::RepeatedEdge, fmt::format("edge \"{}\"-\"{}\" traversed more than once",
                                               id(nodes[k - 1]), id(nodes[k])));
    }
    const auto& es = spec.edges[static_cast<std::size_t>(e)];
    time += transit;
    const bool transit_leg = route.is_transit(k - 1);
    if (transit_leg && !spec.allow_transit) {
      add(Criterion::TransitNotAllowed,
          fmt::format("leg \"{}\"-\"{}\" is marked transit but the mission does not allow transit",
                      id(nodes[k - 1]), id(nodes[k])));
    }
    if (!transit_leg && es.task) {
      time += es.task->duration;
      weight += es.task->priority / es.task->risk;
    }
  }
  report.travel_time = time;
  report.weight = weight;
  // A route with a missing edge has no defined travel time: that is one violation, not two.
  const bool time_known = !report.violates(Criterion::MissingEdge);
  if (time_known && !(time <= spec.time_available * (1.0 + kTimeTolerance))) {
    add(Criterion::OverTime, fmt::format("travel time {:.1f} s exceeds the {:.1f} s available",
                                         time, spec.time_available));
  }
  return report;
}

}  // namespace auvplan
