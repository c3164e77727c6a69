#pragma once
// The priority-vector route decoder of the paper's section V.A (Fig. 5): the encoding PSO
// particles live in and the generator of the GA's initial chromosomes.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

/// How a decoded walk ended.
enum class DecodeEnd {
  Destination,  ///< the walk reached the destination by itself
  DeadEnd,      ///< no unvisited neighbour: the last node was replaced by the destination
  LengthLimit,  ///< the route hit its node limit: the last node was replaced by the destination
};
const char* to_string(DecodeEnd e) noexcept;

/// Decodes a priority vector (one value per waypoint, the paper uses [-100, 100]) into a
/// route: from the start, repeatedly move to the unvisited neighbour of the current node with
/// the highest priority (ties: the lowest index) until the destination is reached. Repair
/// rule (section V.A): at a dead end, or when the route would exceed its node limit, the last
/// node is replaced by the destination (appended instead when the route is only the start);
/// the result may then be infeasible and is left to the cost function.
///
/// Closed tours (start == destination): the start counts as visited until the route holds
/// at least three waypoints, then it becomes a candidate again with its own priority, so the
/// vector's entry for the start decides how eagerly the tour closes. The tour ends when it
/// returns to the start. A tour can therefore never be [s, a, s] (edge s-a twice).
///
/// Visited nodes are marked with an epoch stamp instead of overwriting priorities with
/// -infinity: the same walk, without copying the vector per decode. The decoder holds only
/// reusable buffers; decode() does not allocate once `route` has grown to its largest size.
class PriorityDecoder {
 public:
  /// `max_nodes` limits the route length; 0 means the paper's limit: the number of
  /// waypoints (plus one for a closed tour's return to the start).
  explicit PriorityDecoder(const Mission& mission, std::size_t max_nodes = 0);

  /// Decodes `priority` (size == mission.size()) into `route` (cleared first).
  DecodeEnd decode(std::span<const double> priority, std::vector<NodeIndex>& route);

  std::size_t max_nodes() const noexcept { return max_nodes_; }

 private:
  const Mission& mission_;
  std::size_t max_nodes_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

/// A priority vector in [-100, 100] that decodes exactly to `route` when the route is a
/// structurally valid path (or closed tour) of `mission`: route nodes get decreasing
/// priorities, every other node -100. Used to warm-start PSO and GA.
std::vector<double> priorities_for_route(const Mission& mission, const Route& route);

}  // namespace auvplan
