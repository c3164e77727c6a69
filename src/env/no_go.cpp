#include "auvplan/env/no_go.hpp"

#include <algorithm>
#include <cmath>

namespace auvplan {

bool point_in_polygon(double x, double y, const std::vector<LocalPoint>& poly) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

namespace {

// Parameters t in [0, 1] along p -> q where it meets polygon side a -> b (a touching or
// collinear overlap contributes its end points).
void crossings(const LocalPoint& p, const LocalPoint& q, const LocalPoint& a, const LocalPoint& b,
               std::vector<double>& out) {
  const double rx = q.x - p.x;
  const double ry = q.y - p.y;
  const double sx = b.x - a.x;
  const double sy = b.y - a.y;
  const double denom = rx * sy - ry * sx;
  const double qpx = a.x - p.x;
  const double qpy = a.y - p.y;
  const double len2 = rx * rx + ry * ry;
  const double eps = 1e-12 * std::max(1.0, len2 + sx * sx + sy * sy);
  if (std::abs(denom) <= eps) {
    if (std::abs(qpx * ry - qpy * rx) > eps || len2 == 0.0) return;  // parallel, apart
    // Collinear: the overlap's ends.
    const double t0 = (qpx * rx + qpy * ry) / len2;
    const double t1 = t0 + (sx * rx + sy * ry) / len2;
    const double lo = std::max(0.0, std::min(t0, t1));
    const double hi = std::min(1.0, std::max(t0, t1));
    if (lo <= hi) {
      out.push_back(lo);
      out.push_back(hi);
    }
    return;
  }
  const double t = (qpx * sy - qpy * sx) / denom;
  const double u = (qpx * ry - qpy * rx) / denom;
  if (t >= -1e-12 && t <= 1 + 1e-12 && u >= -1e-12 && u <= 1 + 1e-12) {
    out.push_back(std::clamp(t, 0.0, 1.0));
  }
}

}  // namespace

bool segment_hits_zone(const LocalPoint& p, const LocalPoint& q, const NoGoZone& zone) {
  const auto& poly = zone.polygon;
  // The parts of the segment inside the polygon are bounded by its crossings with the
  // sides; each such piece (or a touching point) is checked against the depth band.
  std::vector<double> ts = {0.0, 1.0};
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    crossings(p, q, poly[j], poly[i], ts);
  }
  std::sort(ts.begin(), ts.end());
  auto depth_at = [&](double t) { return p.z + t * (q.z - p.z); };
  auto in_band = [&](double t0, double t1) {
    const double z0 = std::min(depth_at(t0), depth_at(t1));
    const double z1 = std::max(depth_at(t0), depth_at(t1));
    return z1 >= zone.min_depth && z0 <= zone.max_depth;
  };
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const bool boundary = k != 0 && k + 1 != ts.size();  // a real crossing, not an end
    if (boundary && in_band(ts[k], ts[k])) return true;  // touches the boundary
    if (k + 1 < ts.size() && ts[k + 1] > ts[k]) {
      const double mid = 0.5 * (ts[k] + ts[k + 1]);
      if (point_in_polygon(p.x + mid * (q.x - p.x), p.y + mid * (q.y - p.y), poly) &&
          in_band(ts[k], ts[k + 1])) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace auvplan
