#pragma once
// Ocean currents and what they do to a leg's travel time: the vehicle moves at its speed
// through the water and crabs into the cross-track current to hold the straight track.

#include <memory>
#include <optional>
#include <string>

#include "auvplan/env/geodesy.hpp"
#include "auvplan/env/grid.hpp"

namespace auvplan {

struct CurrentVector {
  double east = 0.0;   ///< m/s
  double north = 0.0;  ///< m/s
};

/// A time-invariant current field in the mission's local frame.
class CurrentField {
 public:
  /// The same current everywhere.
  static CurrentField uniform(double east, double north);
  /// Gridded u/v (eastward/northward, m/s) sampled at local points through `frame`. Where
  /// the grid has no value (land, outside) the current is taken as zero.
  static CurrentField gridded(GeoGrid u, GeoGrid v, LocalFrame frame, DepthInterpolation mode);

  CurrentVector at(const LocalPoint& p) const;
  bool is_uniform() const noexcept { return !u_; }
  /// The u grid (gridded fields only), for plotting and coverage notes.
  const GeoGrid* u_grid() const noexcept { return u_.get(); }
  /// True when `p` is inside the grid (always for a uniform field).
  bool covers(const LocalPoint& p) const;

 private:
  CurrentVector uniform_;
  std::shared_ptr<const GeoGrid> u_;
  std::shared_ptr<const GeoGrid> v_;
  std::optional<LocalFrame> frame_;
  DepthInterpolation mode_ = DepthInterpolation::Linear;
};

/// Ground speed along unit track direction (ex, ey, ez) for a vehicle of water speed
/// `speed` crabbing against horizontal current `c`: c_a + sqrt(V^2 - c_c^2), or 0 when it
/// cannot hold the track (c_c >= V) or makes no headway.
double ground_speed(double ex, double ey, double ez, double speed, const CurrentVector& c);

/// Time to travel the straight leg p -> q, integrating ds / ground speed over sub-segments
/// of at most `step` metres (current sampled at each midpoint); +infinity when some
/// sub-segment cannot be made good.
double leg_transit_time(const LocalPoint& p, const LocalPoint& q, double speed,
                        const CurrentField& field, double step = 100.0);

}  // namespace auvplan
