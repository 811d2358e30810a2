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

std::vector<Segment2> Map2D::segments() const {
  std::vector<Segment2> out;
  for (const MapRectangle& rectangle : rectangles_) {
    const auto corners = rectangle.corners();
    for (std::size_t i = 0; i < corners.size(); ++i) out.push_back({corners[i], corners[(i + 1) % corners.size()]});
  }
  return out;
}

}  // namespace driftlab
