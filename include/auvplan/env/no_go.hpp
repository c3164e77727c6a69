#pragma once
// No-go zones: polygons the vehicle must not cross, optionally only within a depth band.

#include <limits>
#include <string>
#include <vector>

#include "auvplan/env/geodesy.hpp"

namespace auvplan {

struct NoGoZone {
  std::string name;
  std::vector<LocalPoint> polygon;  ///< local x/y, at least 3 vertices, any orientation
  double min_depth = 0.0;           ///< the band the zone applies to, metres
  double max_depth = std::numeric_limits<double>::infinity();
};

/// True when point (x, y) is strictly inside the polygon (even-odd rule).
bool point_in_polygon(double x, double y, const std::vector<LocalPoint>& polygon);

/// True when the straight segment p -> q passes through the zone: some part of it lies
/// inside the polygon (or touches its boundary) at a depth within [min_depth, max_depth].
/// Depth varies linearly along the segment.
bool segment_hits_zone(const LocalPoint& p, const LocalPoint& q, const NoGoZone& zone);

}  // namespace auvplan
