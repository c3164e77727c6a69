#pragma once
// The vehicle's energy budget: battery capacity against hotel load plus propulsion.

#include <utility>
#include <vector>

namespace auvplan {

struct EnergyModel {
  double battery_wh = 0.0;  ///< usable capacity, Wh, > 0
  double hotel_w = 0.0;     ///< sensors, computers, ..., W, >= 0
  /// Propulsion power P(V): k V^3 when `table` is empty, else linear in the table's
  /// (speed m/s, power W) points, ascending speed.
  double k = 0.0;
  std::vector<std::pair<double, double>> table;

  /// Propulsion power at `speed`; InputError-free: callers check `in_range` first.
  double propulsion_w(double speed) const;
  bool in_range(double speed) const;
  /// Seconds the battery lasts at `speed` (hotel + propulsion all the time, also during
  /// tasks: the vehicle keeps moving while it surveys).
  double endurance_s(double speed) const {
    return battery_wh * 3600.0 / (hotel_w + propulsion_w(speed));
  }
};

}  // namespace auvplan
