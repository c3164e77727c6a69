#include "auvplan/env/geodesy.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

namespace auvplan {

LocalFrame::LocalFrame(const GeoPoint& origin)
    : origin_(origin),
      frame_(std::make_unique<GeographicLib::LocalCartesian>(origin.lat, origin.lon, 0.0)) {}

LocalFrame::~LocalFrame() = default;

LocalFrame::LocalFrame(const LocalFrame& other)
    : origin_(other.origin_),
      frame_(std::make_unique<GeographicLib::LocalCartesian>(*other.frame_)) {}

LocalFrame& LocalFrame::operator=(const LocalFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    frame_ = std::make_unique<GeographicLib::LocalCartesian>(*other.frame_);
  }
  return *this;
}

LocalPoint LocalFrame::to_local(const GeoPoint& p) const {
  double x = 0.0;
  double y = 0.0;
  double up = 0.0;
  frame_->Forward(p.lat, p.lon, 0.0, x, y, up);
  return {x, y, p.depth};
}

GeoPoint LocalFrame::to_geo(const LocalPoint& p) const {
  // The sea surface point above (x, y): its height in the tangent plane is the Earth's
  // drop, which Forward gave for h = 0; one Reverse at that height recovers it closely.
  const double r = std::hypot(p.x, p.y);
  const double drop = -r * r / (2.0 * 6371008.8);
  double lat = 0.0;
  double lon = 0.0;
  double h = 0.0;
  frame_->Reverse(p.x, p.y, drop, lat, lon, h);
  return {lat, lon, p.z};
}

GeoPoint waypoint_geo(const WaypointSpec& w, const LocalFrame& frame) {
  if (w.geo) return *w.geo;
  return frame.to_geo({w.x, w.y, w.z});
}

}  // namespace auvplan
