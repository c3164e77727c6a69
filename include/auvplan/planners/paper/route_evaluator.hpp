#pragma once
// The fast candidate evaluation the paper's planners run thousands of times: the eq. 10-14
// cost and the Fig. 4 criteria in O(route length) reads of the Mission's flat arrays.
// evaluate()/validate() stay the reference; tests check this against them.

#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/eval/cost.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan {

struct CandidateScore {
  /// eq. 10 (its eq. 11-13 already penalise lateness). A route breaking a structural
  /// criterion costs kStructuralPenalty per defect on top of the cost of its usable legs.
  double cost = 0.0;
  double travel_time = 0.0;  ///< over the usable legs, seconds
  int defects = 0;           ///< violated structural criteria (Fig. 4, items 1-4)
  bool structurally_valid() const noexcept { return defects == 0; }
  bool feasible = false;  ///< structurally valid and within the time available
};

/// Added per structural defect so that any structurally valid route, however late, ranks
/// better than a broken one, and fewer defects rank better than more.
inline constexpr double kStructuralPenalty = 1e6;

/// Scores node sequences for one mission. Every leg does its task (the paper's model: no
/// transit-only legs). Holds reusable buffers, so score() never allocates.
class RouteEvaluator {
 public:
  RouteEvaluator(const Mission& mission, const CostParams& params);

  CandidateScore score(std::span<const NodeIndex> nodes);

  const Mission& mission() const noexcept { return mission_; }

 private:
  const Mission& mission_;
  CostParams params_;
  double time_limit_;                  ///< time available with a tolerance inside the validator's
  std::vector<double> edge_priority_;  ///< by EdgeIndex, 0 for transit-only edges
  std::vector<double> edge_risk_;
  std::vector<double> node_priority_;  ///< waypoint tasks (node profits)
  std::vector<double> node_risk_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

}  // namespace auvplan
