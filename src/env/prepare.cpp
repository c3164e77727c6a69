#include "auvplan/env/prepare.hpp"

#include "auvplan/model/errors.hpp"

namespace auvplan {

// Until the environment component lands: local missions pass through unchanged and any
// geographic or environment section is refused plainly rather than silently ignored.
EnvironmentReport prepare_environment(MissionSpec& spec) {
  for (const auto& w : spec.waypoints) {
    if (w.geo) throw InputError(spec.source, "$.waypoints", "lat/lon waypoints are not supported yet");
  }
  if (!spec.environment.empty()) {
    throw InputError(spec.source, "$." + spec.environment.begin()->first,
                     "environment sections are not supported yet");
  }
  return {};
}

}  // namespace auvplan
