#include "auvplan/analysis/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace auvplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double relative_gap(double reference, double value) noexcept {
  if (!(reference > 0.0) || std::isnan(value)) return kNaN;
  return (reference - value) / reference;
}

bool is_hit(double gap) noexcept { return gap <= kHitTolerance; }

double mean_of(std::span<const double> values) noexcept {
  double sum = 0.0;
  int count = 0;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++count;
  }
  return count == 0 ? kNaN : sum / count;
}

double max_of(std::span<const double> values) noexcept {
  double best = kNaN;
  for (const double v : values) {
    if (!std::isnan(v) && (std::isnan(best) || v > best)) best = v;
  }
  return best;
}

double min_of(std::span<const double> values) noexcept {
  double best = kNaN;
  for (const double v : values) {
    if (!std::isnan(v) && (std::isnan(best) || v < best)) best = v;
  }
  return best;
}

double median_of(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (const double x : values) {
    if (!std::isnan(x)) v.push_back(x);
  }
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace auvplan
