#include "auvplan/env/current.hpp"

#include <cmath>
#include <limits>

namespace auvplan {

CurrentField CurrentField::uniform(double east, double north) {
  CurrentField f;
  f.uniform_ = {east, north};
  return f;
}

CurrentField CurrentField::gridded(GeoGrid u, GeoGrid v, LocalFrame frame,
                                   DepthInterpolation mode) {
  CurrentField f;
  f.u_ = std::make_shared<const GeoGrid>(std::move(u));
  f.v_ = std::make_shared<const GeoGrid>(std::move(v));
  f.frame_ = std::move(frame);
  f.mode_ = mode;
  return f;
}

CurrentVector CurrentField::at(const LocalPoint& p) const {
  if (!u_) return uniform_;
  const GeoPoint g = frame_->to_geo(p);
  const double u = u_->sample(g.lat, g.lon, g.depth, mode_);
  const double v = v_->sample(g.lat, g.lon, g.depth, mode_);
  return {std::isnan(u) ? 0.0 : u, std::isnan(v) ? 0.0 : v};
}

bool CurrentField::covers(const LocalPoint& p) const {
  if (!u_) return true;
  const GeoPoint g = frame_->to_geo(p);
  return u_->covers(g.lat, g.lon);
}

double ground_speed(double ex, double ey, double ez, double speed, const CurrentVector& c) {
  const double along = c.east * ex + c.north * ey;
  const double cx = c.east - along * ex;
  const double cy = c.north - along * ey;
  const double cz = -along * ez;
  const double cross2 = cx * cx + cy * cy + cz * cz;
  const double v2 = speed * speed;
  if (cross2 >= v2) return 0.0;
  const double g = along + std::sqrt(v2 - cross2);
  return g > 0.0 ? g : 0.0;
}

double leg_transit_time(const LocalPoint& p, const LocalPoint& q, double speed,
                        const CurrentField& field, double step) {
  const double dx = q.x - p.x;
  const double dy = q.y - p.y;
  const double dz = q.z - p.z;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (d == 0.0) return 0.0;
  const double ex = dx / d;
  const double ey = dy / d;
  const double ez = dz / d;
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(d / step)));
  const double ds = d / static_cast<double>(n);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    const CurrentVector c = field.at({p.x + s * dx, p.y + s * dy, p.z + s * dz});
    const double g = ground_speed(ex, ey, ez, speed, c);
    if (g <= 0.0) return std::numeric_limits<double>::infinity();
    t += ds / g;
  }
  return t;
}

}  // namespace auvplan
