#pragma once
// One SVG page about a route: the top view (route over the waypoints, legs shaded by task
// weight, no-go zones, current arrows), the depth profile, the task timeline against the
// time available and the planner's convergence curve.

#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

struct PlotOptions {
  std::vector<double> convergence;  ///< best cost (or -weight) per iteration, may be empty
  std::string title;                ///< default: the mission name
};

/// The SVG document. Element groups carry ids (top-view, edges, route, waypoints,
/// currents, no-go-zones, depth-profile, timeline, time-available, convergence) so tools
/// and tests can find them.
std::string plot_route_svg(const Mission& mission, const Route& route,
                           const PlotOptions& options = {});

}  // namespace auvplan
