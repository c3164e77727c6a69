#pragma once
// The local east-north-down frame of a mission origin (WGS-84, GeographicLib).

#include <memory>

#include "auvplan/model/mission_spec.hpp"

namespace GeographicLib {
class LocalCartesian;
}

namespace auvplan {

struct LocalPoint {
  double x = 0.0;  ///< metres east of the origin
  double y = 0.0;  ///< metres north of the origin
  double z = 0.0;  ///< metres depth, positive down
};

/// Converts between latitude/longitude/depth and local x/y/z around `origin`. Horizontal
/// coordinates come from GeographicLib's LocalCartesian (tangent plane at the origin);
/// depth is carried through unchanged rather than taken from the tangent plane, so a
/// waypoint 10 km away at 50 m depth stays at z = 50 and not 57.8 (the Earth's drop).
class LocalFrame {
 public:
  explicit LocalFrame(const GeoPoint& origin);
  ~LocalFrame();
  LocalFrame(const LocalFrame& other);
  LocalFrame& operator=(const LocalFrame& other);

  LocalPoint to_local(const GeoPoint& p) const;
  /// Longitude in [-180, 180).
  GeoPoint to_geo(const LocalPoint& p) const;
  const GeoPoint& origin() const noexcept { return origin_; }

 private:
  GeoPoint origin_;
  std::unique_ptr<GeographicLib::LocalCartesian> frame_;
};

/// The geographic position of waypoint `w`: its own lat/lon when given, else converted
/// from x/y with `frame`.
GeoPoint waypoint_geo(const WaypointSpec& w, const LocalFrame& frame);

}  // namespace auvplan
