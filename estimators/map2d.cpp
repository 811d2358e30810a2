// SPDX-License-Identifier: Apache-2.0
#include "estimators/map2d.h"

#include <cmath>

namespace driftlab {

std::vector<Eigen::Vector2d> MapRectangle::corners() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const Eigen::Vector2d u(c, s), v(-s, c);
  const double hx = half_extents_m.x(), hy = half_extents_m.y();
  return {center_m + hx * u + hy * v, center_m - hx * u + hy * v, center_m - hx * u - hy * v,
          center_m + hx * u - hy * v};
}

bool MapRectangle::contains(const Eigen::Vector2d& p_m) const {
  const Eigen::Vector2d q = p_m - center_m;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return std::abs(c * q.x() + s * q.y()) <= half_extents_m.x() && std::abs(-s * q.x() + c * q.y()) <= half_extents_m.y();
}

std::vector<Segment2> Map2D::segments() const {
  std::vector<Segment2> out;
  for (const MapRectangle& rectangle : rectangles_) {
    const auto corners = rectangle.corners();
    for (std::size_t i = 0; i < corners.size(); ++i) out.push_back({corners[i], corners[(i + 1) % corners.size()]});
  }
  return out;
}

bool Map2D::bounds(Eigen::Vector2d* lo_m, Eigen::Vector2d* hi_m) const {
  const std::vector<Segment2> all = segments();
  if (all.empty()) return false;
  Eigen::Vector2d lo = all[0].from_m, hi = lo;
  for (const Segment2& s : all) {
    lo = lo.cwiseMin(s.from_m).cwiseMin(s.to_m);
    hi = hi.cwiseMax(s.from_m).cwiseMax(s.to_m);
  }
  *lo_m = lo;
  *hi_m = hi;
  return true;
}

}  // namespace driftlab
