#pragma once
// The mission as the local search reads it: for every leg a->b its time and weight in each
// of its two modes (task done, or transit only), straight from the Mission's flat matrices.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "auvplan/model/mission.hpp"

namespace auvplan::search {

/// How a leg is travelled: doing the edge's task, or passing through (allow_transit).
enum LegMode : std::uint8_t { kTask = 0, kTransit = 1 };

class LegTable {
 public:
  /// Keeps pointers into `mission`, which must outlive the table.
  explicit LegTable(const Mission& mission);

  std::size_t size() const noexcept { return n_; }
  NodeIndex start() const noexcept { return start_; }
  NodeIndex destination() const noexcept { return destination_; }
  bool closed_tour() const noexcept { return start_ == destination_; }
  bool allow_transit() const noexcept { return allow_transit_; }
  /// The time available with a relative margin well inside the validator's tolerance.
  double budget() const noexcept { return budget_; }

  double time(NodeIndex a, NodeIndex b, std::uint8_t mode) const noexcept {
    const std::size_t k = at(a, b);
    return mode == kTransit ? transit_[k] : leg_[k];
  }
  double weight(NodeIndex a, NodeIndex b, std::uint8_t mode) const noexcept {
    return mode == kTransit ? 0.0 : weight_[at(a, b)];
  }
  /// An edge exists and the leg a->b can be travelled (finite time).
  bool usable(NodeIndex a, NodeIndex b) const noexcept { return leg_[at(a, b)] < kInfinity; }
  /// Both modes are worth considering: transit allowed, the task has weight and takes time.
  bool has_choice(NodeIndex a, NodeIndex b) const noexcept {
    const std::size_t k = at(a, b);
    return allow_transit_ && weight_[k] > 0.0 && leg_[k] > transit_[k];
  }
  /// The dominant mode of a leg without a choice (transit when the task is worthless).
  std::uint8_t default_mode(NodeIndex a, NodeIndex b) const noexcept {
    const std::size_t k = at(a, b);
    return (allow_transit_ && weight_[k] <= 0.0 && transit_[k] < leg_[k]) ? kTransit : kTask;
  }
  /// Row-major n x n task times and task weights (a -> b at a * size() + b).
  const double* task_times() const noexcept { return leg_; }
  const double* task_weights() const noexcept { return weight_; }
  double node_weight(NodeIndex i) const noexcept {
    return node_weight_[static_cast<std::size_t>(i)];
  }
  double node_time(NodeIndex i) const noexcept { return node_time_[static_cast<std::size_t>(i)]; }
  /// Some route through i might fit: the quickest way from the start to i, i's own time and
  /// the quickest way on to the destination fit the budget. A waypoint that fails (cut off
  /// by closed edges, already flown in a re-plan, too far) is never a candidate.
  bool reachable(NodeIndex i) const noexcept {
    return reachable_[static_cast<std::size_t>(i)] != 0;
  }

 private:
  std::size_t at(NodeIndex a, NodeIndex b) const noexcept {
    return static_cast<std::size_t>(a) * n_ + static_cast<std::size_t>(b);
  }

  std::size_t n_ = 0;
  NodeIndex start_ = 0;
  NodeIndex destination_ = 0;
  bool allow_transit_ = false;
  double budget_ = 0.0;
  const double* leg_ = nullptr;
  const double* transit_ = nullptr;
  const double* weight_ = nullptr;
  std::vector<double> node_weight_;
  std::vector<double> node_time_;
  std::vector<char> reachable_;
};

}  // namespace auvplan::search
