#include "auvplan/planners/paper/priority_decoder.hpp"

#include <algorithm>
#include <limits>

#include "auvplan/model/errors.hpp"

namespace auvplan {

const char* to_string(DecodeEnd e) noexcept {
  switch (e) {
    case DecodeEnd::Destination:
      return "destination";
    case DecodeEnd::DeadEnd:
      return "dead-end";
    case DecodeEnd::LengthLimit:
      return "length-limit";
  }
  return "?";
}

PriorityDecoder::PriorityDecoder(const Mission& mission, std::size_t max_nodes)
    : mission_(mission),
      max_nodes_(max_nodes != 0 ? max_nodes : mission.size() + (mission.closed_tour() ? 1 : 0)),
      stamp_(mission.size(), 0) {
  // A route needs room for the start and the destination at least.
  max_nodes_ = std::max<std::size_t>(max_nodes_, 2);
}

DecodeEnd PriorityDecoder::decode(std::span<const double> priority, std::vector<NodeIndex>& route) {
  if (priority.size() != mission_.size()) {
    throw InternalError("priority vector size does not match the mission");
  }
  if (++epoch_ == 0) {  // wrapped: old stamps could alias the new epoch
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    epoch_ = 1;
  }
  const NodeIndex start = mission_.start();
  const NodeIndex dest = mission_.destination();
  const bool closed = start == dest;

  route.clear();
  route.push_back(start);
  stamp_[static_cast<std::size_t>(start)] = epoch_;
  NodeIndex current = start;

  auto repair = [&](DecodeEnd why) {
    if (route.size() >= 2) {
      route.back() = dest;
    } else {
      route.push_back(dest);
    }
    return why;
  };

  for (;;) {
    // The start of a closed tour may be re-entered once the tour has three waypoints.
    const bool may_close = closed && route.size() >= 3;
    NodeIndex best = -1;
    double best_priority = -std::numeric_limits<double>::infinity();
    for (const NodeIndex v : mission_.neighbours(current)) {
      const auto vi = static_cast<std::size_t>(v);
      if (stamp_[vi] == epoch_ && !(may_close && v == start)) continue;
      if (best < 0 || priority[vi] > best_priority) {
        best = v;
        best_priority = priority[vi];
      }
    }
    if (best < 0) return repair(DecodeEnd::DeadEnd);
    if (route.size() + 1 > max_nodes_) return repair(DecodeEnd::LengthLimit);
    route.push_back(best);
    stamp_[static_cast<std::size_t>(best)] = epoch_;
    if (best == dest) return DecodeEnd::Destination;
    current = best;
  }
}

std::vector<double> priorities_for_route(const Mission& mission, const Route& route) {
  std::vector<double> u(mission.size(), -100.0);
  const auto& nodes = route.nodes;
  if (nodes.size() < 2) return u;
  // Positions 1..last get strictly decreasing values in (-99, 100]; for a closed tour the
  // final return is driven by the start's entry, just above the off-route nodes.
  const bool closed = mission.closed_tour() && nodes.front() == nodes.back();
  const std::size_t last = closed ? nodes.size() - 2 : nodes.size() - 1;
  const double step = 198.0 / static_cast<double>(last + 1);
  for (std::size_t k = 1; k <= last; ++k) {
    const auto i = nodes[k];
    if (i >= 0 && static_cast<std::size_t>(i) < u.size()) {
      u[static_cast<std::size_t>(i)] = 100.0 - step * static_cast<double>(k - 1);
    }
  }
  if (closed) u[static_cast<std::size_t>(nodes.front())] = -99.5;
  return u;
}

}  // namespace auvplan
