// Placeholder until the paper planner lands; replaced (deleted) by its implementation.
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/factories.hpp"

namespace auvplan {
std::unique_ptr<Planner> make_ga_planner(const PlannerParams& /*params*/) {
  throw InputError("", "--planner", "planner not available in this build yet");
}
}  // namespace auvplan
