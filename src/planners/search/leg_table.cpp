#include "planners/search/leg_table.hpp"

#include "auvplan/model/quickest_times.hpp"

namespace auvplan::search {

LegTable::LegTable(const Mission& mission)
    : n_(mission.size()),
      start_(mission.start()),
      destination_(mission.destination()),
      allow_transit_(mission.allow_transit()),
      // Our sums run in another order than the validator's; stay well inside its tolerance.
      budget_(mission.time_available() * (1.0 + 1e-11)),
      leg_(mission.leg_time_matrix().data().data()),
      transit_(mission.transit_time_matrix().data().data()),
      weight_(mission.edge_weight_matrix().data().data()) {
  node_weight_.resize(n_);
  node_time_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    node_weight_[i] = mission.node_weight(static_cast<NodeIndex>(i));
    node_time_[i] = mission.node_time(static_cast<NodeIndex>(i));
  }
  // One quickest-time bound for both planners (the exact planner's reduction).
  const QuickestTimes quickest = quickest_times(mission);
  reachable_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    reachable_[i] = quickest.may_visit(mission, static_cast<NodeIndex>(i), budget_) ? 1 : 0;
  }
}

}  // namespace auvplan::search
