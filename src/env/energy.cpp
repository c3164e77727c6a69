#include "auvplan/env/energy.hpp"

#include <algorithm>

namespace auvplan {

bool EnergyModel::in_range(double speed) const {
  if (table.empty()) return true;
  return speed >= table.front().first && speed <= table.back().first;
}

double EnergyModel::propulsion_w(double speed) const {
  if (table.empty()) return k * speed * speed * speed;
  if (table.size() == 1) return table.front().second;
  auto it = std::upper_bound(table.begin(), table.end(), speed,
                             [](double s, const auto& row) { return s < row.first; });
  if (it == table.begin()) return table.front().second;
  if (it == table.end()) return table.back().second;
  const auto& [s1, p1] = *it;
  const auto& [s0, p0] = *(it - 1);
  return p0 + (p1 - p0) * (speed - s0) / (s1 - s0);
}

}  // namespace auvplan
