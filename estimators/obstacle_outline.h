// SPDX-License-Identifier: Apache-2.0
// The outline of a map's obstacles taken together: the pieces of their
// rectangles' edges that have free space on their outer side. Where two
// rectangles overlap or abut (walls meeting at a corner, a wall run in
// segments), the edges inside the other, or face to face with it, are not
// outline: a point inside a wall lies as deep as the distance to this
// outline, not to the nearest edge of its own rectangle.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "estimators/box_buckets.h"
#include "estimators/map2d.h"

namespace driftlab {

class ObstacleOutline {
 public:
  // The outline of `rectangles`, its pieces filed in buckets of `bucket_m`
  // over `columns` × `rows` from `origin_m` (past them, in the edge buckets).
  ObstacleOutline(const std::vector<MapRectangle>& rectangles, const Eigen::Vector2d& origin_m, double bucket_m,
                  int columns, int rows);

  const std::vector<Segment2>& pieces() const { return pieces_; }
  // The distance from p to the outline, given that it is at most `bound`; `bound` when none is nearer.
  double nearest(const Eigen::Vector2d& p, double bound);

 private:
  std::vector<Segment2> pieces_;
  BoxBuckets buckets_;
};

}  // namespace driftlab
