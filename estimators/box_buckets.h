// SPDX-License-Identifier: Apache-2.0
// Axis-aligned boxes (a map's rectangles, its outline's pieces) filed by the
// square buckets of a grid they touch, to visit the few near a point or a
// box without walking them all: how the likelihood field measures each
// cell's distance on maps of many obstacles.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimators/map2d.h"

namespace driftlab {

class BoxBuckets {
 public:
  struct Box {
    Eigen::Vector2d lo, hi;
  };
  // Buckets of `bucket_m` (> 0) over [origin, origin + columns·rows buckets);
  // a box past the grid is filed in its edge buckets.
  BoxBuckets(const std::vector<Box>& boxes, const Eigen::Vector2d& origin_m, double bucket_m, int columns, int rows);

  // Calls visit(i) once for each box i filed in a bucket within `reach` of
  // the box [lo, hi] (a point: lo = hi): every box that near, and some
  // farther (the visitor measures).
  template <typename Visit>
  void near(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double reach, Visit&& visit);

  // The least distance(i) over the boxes near p, given that it is at most
  // `bound` (`bound` when none is nearer); distance(i) is measured only for
  // a box nearer than the best so far, and must be at least the box's own.
  template <typename Distance>
  double nearest(const Eigen::Vector2d& p, double bound, Distance&& distance);

  const Box& box(std::size_t i) const { return boxes_[i]; }
  // The squared distance from p to box i (0 inside it).
  double squared_distance(std::size_t i, const Eigen::Vector2d& p) const;

 private:
  int bucket(double v, double origin, int count) const;

  std::vector<Box> boxes_;
  Eigen::Vector2d origin_m_;
  double bucket_m_;
  int columns_, rows_;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::vector<std::uint64_t> visited_;
  std::uint64_t stamp_ = 0;
};

// Each rectangle's bounding box, in order.
std::vector<BoxBuckets::Box> boxes_of(const std::vector<MapRectangle>& rectangles);

template <typename Visit>
void BoxBuckets::near(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double reach, Visit&& visit) {
  ++stamp_;
  for (int y = bucket(lo.y() - reach, origin_m_.y(), rows_); y <= bucket(hi.y() + reach, origin_m_.y(), rows_); ++y) {
    for (int x = bucket(lo.x() - reach, origin_m_.x(), columns_); x <= bucket(hi.x() + reach, origin_m_.x(), columns_); ++x) {
      for (const std::uint32_t i : buckets_[static_cast<std::size_t>(y) * static_cast<std::size_t>(columns_) + x]) {
        if (visited_[i] == stamp_) continue;
        visited_[i] = stamp_;
        visit(static_cast<std::size_t>(i));
      }
    }
  }
}

template <typename Distance>
double BoxBuckets::nearest(const Eigen::Vector2d& p, double bound, Distance&& distance) {
  double best = bound;
  near(p, p, bound, [&](std::size_t i) {
    if (squared_distance(i, p) >= best * best) return;  // its box is no nearer
    best = std::min(best, distance(i));
  });
  return best;
}

}  // namespace driftlab
