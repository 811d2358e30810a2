// SPDX-License-Identifier: Apache-2.0
#include "estimators/box_buckets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace driftlab {

BoxBuckets::BoxBuckets(const std::vector<Box>& boxes, const Eigen::Vector2d& origin_m, double bucket_m, int columns,
                       int rows)
    : boxes_(boxes), origin_m_(origin_m), bucket_m_(bucket_m), columns_(std::max(1, columns)), rows_(std::max(1, rows)),
      buckets_(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_)), visited_(boxes.size(), 0) {
  if (!(bucket_m > 0.0) || boxes.size() > 0xffffffffu) throw std::invalid_argument("box buckets: bucket > 0, < 2^32 boxes");
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    for (int y = bucket(b.lo.y(), origin_m_.y(), rows_); y <= bucket(b.hi.y(), origin_m_.y(), rows_); ++y) {
      for (int x = bucket(b.lo.x(), origin_m_.x(), columns_); x <= bucket(b.hi.x(), origin_m_.x(), columns_); ++x) {
        buckets_[static_cast<std::size_t>(y) * static_cast<std::size_t>(columns_) + x].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
}

double BoxBuckets::squared_distance(std::size_t i, const Eigen::Vector2d& p) const {
  const Box& b = boxes_[i];
  const double dx = std::max({b.lo.x() - p.x(), 0.0, p.x() - b.hi.x()});
  const double dy = std::max({b.lo.y() - p.y(), 0.0, p.y() - b.hi.y()});
  return dx * dx + dy * dy;
}

std::vector<BoxBuckets::Box> boxes_of(const std::vector<MapRectangle>& rectangles) {
  std::vector<BoxBuckets::Box> boxes;
  for (const MapRectangle& r : rectangles) {
    BoxBuckets::Box box{r.center_m, r.center_m};
    for (const Eigen::Vector2d& corner : r.corners()) box.lo = box.lo.cwiseMin(corner), box.hi = box.hi.cwiseMax(corner);
    boxes.push_back(box);
  }
  return boxes;
}

int BoxBuckets::bucket(double v, double origin, int count) const {
  const double at = std::floor((v - origin) / bucket_m_);
  if (!(at > 0.0)) return 0;  // below the grid, or NaN
  return at >= count - 1 ? count - 1 : static_cast<int>(at);
}

}  // namespace driftlab
