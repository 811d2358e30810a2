// SPDX-License-Identifier: Apache-2.0
#include "estimators/obstacle_outline.h"

#include <algorithm>
#include <cmath>

namespace driftlab {

namespace {

BoxBuckets::Box box_of(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return {a.cwiseMin(b), a.cwiseMax(b)}; }

// The part [t0, t1] of the segment a + t(b − a), t in [0, 1], inside or on
// rectangle r (Liang and Barsky's clipping in r's frame); false for none.
bool clip(const MapRectangle& r, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double* t0, double* t1) {
  const double c = std::cos(r.yaw_rad), s = std::sin(r.yaw_rad);
  const auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - r.center_m;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  const Eigen::Vector2d p = local(a), q = local(b), d = q - p;
  double lo = 0.0, hi = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double half = r.half_extents_m[axis];
    // −half ≤ p + t·d ≤ half along this axis.
    if (std::abs(d[axis]) < 1e-15) {
      if (std::abs(p[axis]) > half) return false;
      continue;
    }
    double enter = (-half - p[axis]) / d[axis], leave = (half - p[axis]) / d[axis];
    if (enter > leave) std::swap(enter, leave);
    lo = std::max(lo, enter), hi = std::min(hi, leave);
    if (lo > hi) return false;
  }
  *t0 = lo, *t1 = hi;
  return true;
}

// Each rectangle's edges, split where another rectangle begins or ends
// along them; a piece is outline when the point just past its middle, on
// its outer side, lies in no rectangle.
std::vector<Segment2> outline_pieces(const std::vector<MapRectangle>& rectangles, BoxBuckets& near) {
  constexpr double kOuterStep_m = 1e-7;
  std::vector<Segment2> pieces;
  std::vector<double> cuts;
  for (std::size_t i = 0; i < rectangles.size(); ++i) {
    const std::vector<Eigen::Vector2d> corners = rectangles[i].corners();
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const Eigen::Vector2d a = corners[k], b = corners[(k + 1) % corners.size()];
      const Eigen::Vector2d along = b - a;
      const double length = along.norm();
      if (!(length > 0.0)) continue;
      const Eigen::Vector2d outward(along.y() / length, -along.x() / length);  // the corners run counter-clockwise
      const BoxBuckets::Box edge = box_of(a, b);
      cuts.assign({0.0, 1.0});
      std::vector<std::size_t> others;
      near.near(edge.lo, edge.hi, kOuterStep_m, [&](std::size_t j) {
        if (j == i) return;
        others.push_back(j);
        double t0, t1;
        if (clip(rectangles[j], a, b, &t0, &t1)) cuts.push_back(t0), cuts.push_back(t1);
      });
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        if (!(cuts[c + 1] - cuts[c] > 1e-12)) continue;
        const Eigen::Vector2d middle = a + 0.5 * (cuts[c] + cuts[c + 1]) * along;
        const Eigen::Vector2d outside = middle + kOuterStep_m * outward;
        const bool covered =
            std::any_of(others.begin(), others.end(), [&](std::size_t j) { return rectangles[j].contains(outside); });
        if (!covered) pieces.push_back({a + cuts[c] * along, a + cuts[c + 1] * along});
      }
    }
  }
  return pieces;
}

std::vector<BoxBuckets::Box> piece_boxes(const std::vector<Segment2>& pieces) {
  std::vector<BoxBuckets::Box> boxes;
  for (const Segment2& piece : pieces) boxes.push_back(box_of(piece.from_m, piece.to_m));
  return boxes;
}

double distance_to_segment(const Segment2& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = s.to_m - s.from_m;
  const double squared = d.squaredNorm();
  const double t = squared > 0.0 ? std::clamp((p - s.from_m).dot(d) / squared, 0.0, 1.0) : 0.0;
  return (s.from_m + t * d - p).norm();
}

}  // namespace

ObstacleOutline::ObstacleOutline(const std::vector<MapRectangle>& rectangles, const Eigen::Vector2d& origin_m,
                                 double bucket_m, int columns, int rows)
    : buckets_({}, origin_m, bucket_m, columns, rows) {
  BoxBuckets by_rectangle(boxes_of(rectangles), origin_m, bucket_m, columns, rows);
  pieces_ = outline_pieces(rectangles, by_rectangle);
  buckets_ = BoxBuckets(piece_boxes(pieces_), origin_m, bucket_m, columns, rows);
}

double ObstacleOutline::nearest(const Eigen::Vector2d& p, double bound) {
  return buckets_.nearest(p, bound, [&](std::size_t i) { return distance_to_segment(pieces_[i], p); });
}

}  // namespace driftlab
