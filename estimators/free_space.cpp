// SPDX-License-Identifier: Apache-2.0
#include "estimators/free_space.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace driftlab {

namespace {

double distance_to_segment(const Eigen::Vector2d& p, const Segment2& s) {
  const Eigen::Vector2d e = s.to_m - s.from_m;
  const double length2 = e.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - s.from_m).dot(e) / length2, 0.0, 1.0) : 0.0;
  return (s.from_m + t * e - p).norm();
}

}  // namespace

double FreeSpace::cells_over(const Map2D& map, double cell_m) {
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) return 0.0;
  // One spare cell all round, as the constructor lays them.
  return (std::ceil((hi.x() - lo.x() + cell_m) / cell_m) + 1.0) * (std::ceil((hi.y() - lo.y() + cell_m) / cell_m) + 1.0);
}

// Long: the grid laid out, the walls rasterized, the outside flooded and
// the clearance kept, each stage over the grid the one before it left.
FreeSpace::FreeSpace(const Map2D& map, double cell_m, double clearance_m) : cell_m_(cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) throw std::invalid_argument("free space: cell size must be > 0");
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("free space: clearance must be >= 0");
  }
  const std::vector<Segment2> segments = map.segments();
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) return;
  // One spare cell all round, so the outside is connected along the border.
  origin_m_ = lo - Eigen::Vector2d(cell_m_, cell_m_);
  const double columns = std::ceil((hi.x() - origin_m_.x()) / cell_m_) + 1.0;
  const double rows = std::ceil((hi.y() - origin_m_.y()) / cell_m_) + 1.0;
  if (!(columns * rows <= static_cast<double>(kMostCells))) {
    char what[160];
    std::snprintf(what, sizeof what, "free space: the map spans %.0f x %.0f m, %.3g cells of %g m; at most %.0e",
                  hi.x() - lo.x(), hi.y() - lo.y(), columns * rows, cell_m_, static_cast<double>(kMostCells));
    throw std::invalid_argument(what);
  }
  columns_ = static_cast<int>(columns);
  rows_ = static_cast<int>(rows);
  const std::size_t cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);

  // Distance from each cell centre to the nearest surface, visiting only the
  // cells near each segment; and which centres lie inside an obstacle.
  const double reach = std::max(clearance_m, cell_m_);
  std::vector<double> distance(cells, std::numeric_limits<double>::infinity());
  std::vector<bool>& solid = solid_;
  solid.assign(cells, false);
  auto visit = [&](Eigen::Vector2d box_lo, Eigen::Vector2d box_hi, auto&& f) {
    const int x0 = std::max(0, static_cast<int>(std::floor((box_lo.x() - origin_m_.x()) / cell_m_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((box_lo.y() - origin_m_.y()) / cell_m_)));
    const int x1 = std::min(columns_ - 1, static_cast<int>(std::floor((box_hi.x() - origin_m_.x()) / cell_m_)));
    const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((box_hi.y() - origin_m_.y()) / cell_m_)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::int64_t c = static_cast<std::int64_t>(y) * columns_ + x;
        f(static_cast<std::size_t>(c), cell_center(c));
      }
    }
  };
  const Eigen::Vector2d margin(reach, reach);
  for (const Segment2& s : segments) {
    visit(s.from_m.cwiseMin(s.to_m) - margin, s.from_m.cwiseMax(s.to_m) + margin,
          [&](std::size_t c, const Eigen::Vector2d& p) { distance[c] = std::min(distance[c], distance_to_segment(p, s)); });
  }
  for (const MapRectangle& r : map.rectangles()) {
    const double radius = r.half_extents_m.norm();
    visit(r.center_m - Eigen::Vector2d(radius, radius), r.center_m + Eigen::Vector2d(radius, radius),
          [&](std::size_t c, const Eigen::Vector2d& p) { if (r.contains(p)) solid[c] = true; });
  }
  // What the map does not know (an occupancy grid's unknown cells) holds no pose.
  std::vector<bool> unknown(cells, false);
  for (const MapRectangle& r : map.unknown()) {
    const double radius = r.half_extents_m.norm();
    visit(r.center_m - Eigen::Vector2d(radius, radius), r.center_m + Eigen::Vector2d(radius, radius),
          [&](std::size_t c, const Eigen::Vector2d& p) { if (r.contains(p)) unknown[c] = true; });
  }

  // The outside: flood from the border through cells no wall passes near
  // (half a cell's diagonal, so a thin wall is a closed barrier of cells).
  const double barrier_m = 0.5 * std::sqrt(2.0) * cell_m_;
  auto passable = [&](std::size_t c) { return !solid[c] && distance[c] > barrier_m; };
  std::vector<bool> outside(cells, false);
  std::vector<std::int64_t> stack;
  for (int x = 0; x < columns_; ++x) {
    stack.push_back(x);
    stack.push_back(static_cast<std::int64_t>(rows_ - 1) * columns_ + x);
  }
  for (int y = 0; y < rows_; ++y) {
    stack.push_back(static_cast<std::int64_t>(y) * columns_);
    stack.push_back(static_cast<std::int64_t>(y) * columns_ + columns_ - 1);
  }
  while (!stack.empty()) {
    const std::int64_t c = stack.back();
    stack.pop_back();
    const auto u = static_cast<std::size_t>(c);
    if (outside[u] || !passable(u)) continue;
    outside[u] = true;
    const int x = static_cast<int>(c % columns_), y = static_cast<int>(c / columns_);
    if (x > 0) stack.push_back(c - 1);
    if (x + 1 < columns_) stack.push_back(c + 1);
    if (y > 0) stack.push_back(c - columns_);
    if (y + 1 < rows_) stack.push_back(c + columns_);
  }
  enclosed_.assign(cells, false);
  bool any_enclosed = false;
  for (std::size_t c = 0; c < cells; ++c) {
    enclosed_[c] = !outside[c] && passable(c);
    any_enclosed = any_enclosed || enclosed_[c];
  }
  if (!any_enclosed) {
    for (std::size_t c = 0; c < cells; ++c) enclosed_[c] = passable(c);
  }
  free_.assign(cells, false);
  for (std::size_t c = 0; c < cells; ++c) {
    free_[c] = enclosed_[c] && !unknown[c] && distance[c] >= clearance_m;
    if (free_[c]) free_cells_.push_back(static_cast<std::int64_t>(c));
  }
}

Eigen::Vector2d FreeSpace::cell_center(std::int64_t cell) const {
  const auto x = static_cast<double>(cell % columns_), y = static_cast<double>(cell / columns_);
  return origin_m_ + cell_m_ * Eigen::Vector2d(x + 0.5, y + 0.5);
}

Pose2 FreeSpace::sample_pose(RandomStream& random) const {
  if (free_cells_.empty()) throw std::logic_error("free space: no free cell to sample from");
  const auto pick = std::min(free_cells_.size() - 1,
                             static_cast<std::size_t>(random.uniform01() * static_cast<double>(free_cells_.size())));
  const Eigen::Vector2d corner = cell_center(free_cells_[pick]) - Eigen::Vector2d(0.5 * cell_m_, 0.5 * cell_m_);
  const double x = corner.x() + cell_m_ * random.uniform01();
  const double y = corner.y() + cell_m_ * random.uniform01();
  const double theta = wrap_angle(M_PI * (2.0 * random.uniform01() - 1.0));
  return {x, y, theta};
}

}  // namespace driftlab
