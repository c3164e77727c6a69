#pragma once
// The independent route validator: the feasibility criteria of Fig. 4, each violation
// reported. It recomputes times from the mission spec (coordinates, tasks), not from the
// matrices planners read, so a planner bug and a matrix bug cannot hide each other.

#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

enum class Criterion {
  Empty,              ///< fewer than two waypoints
  WrongStart,         ///< does not start at the mission start
  WrongEnd,           ///< does not end at the mission destination
  UnknownWaypoint,    ///< an index outside the mission
  MissingEdge,        ///< consecutive waypoints with no edge (or no usable leg)
  RepeatedNode,       ///< a waypoint visited twice (start==destination closes once)
  RepeatedEdge,       ///< an edge traversed twice
  TransitNotAllowed,  ///< a transit leg in a mission without allow_transit
  OverTime,           ///< travel time exceeds the time available
};

struct Violation {
  Criterion criterion;
  std::string message;  ///< names the waypoint ids / times involved
};

struct ValidationReport {
  std::vector<Violation> violations;
  double travel_time = 0.0;  ///< recomputed independently
  double weight = 0.0;       ///< recomputed independently
  bool ok() const noexcept { return violations.empty(); }
  bool violates(Criterion c) const noexcept;
  std::string summary() const;  ///< "ok" or the messages joined by "; "
};

/// Relative tolerance on the time budget, so that round-off never flips feasibility.
inline constexpr double kTimeTolerance = 1e-9;

ValidationReport validate(const Mission& mission, const Route& route);

const char* to_string(Criterion c) noexcept;

}  // namespace auvplan
