// SPDX-License-Identifier: Apache-2.0
#include "estimators/map_ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace driftlab {

namespace {
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

MapRayCaster::MapRayCaster(const Map2D& map, double cell_m) : segments_(map.segments()), cell_m_(cell_m) {
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) return;
  grid_min_m_ = lo - Eigen::Vector2d(cell_m_, cell_m_);
  columns_ = static_cast<int>(std::ceil((hi.x() - grid_min_m_.x()) / cell_m_)) + 2;
  rows_ = static_cast<int>(std::ceil((hi.y() - grid_min_m_.y()) / cell_m_)) + 2;
  // Each segment goes into every cell its bounding box touches (conservative,
  // and tight for the axis-aligned walls that dominate floor plans).
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(columns_) * rows_);
  for (std::uint32_t i = 0; i < segments_.size(); ++i) {
    const Eigen::Vector2d a = (segments_[i].from_m - grid_min_m_) / cell_m_, b = (segments_[i].to_m - grid_min_m_) / cell_m_;
    const int x0 = static_cast<int>(std::floor(std::min(a.x(), b.x()))), x1 = static_cast<int>(std::floor(std::max(a.x(), b.x())));
    const int y0 = static_cast<int>(std::floor(std::min(a.y(), b.y()))), y1 = static_cast<int>(std::floor(std::max(a.y(), b.y())));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) cells[static_cast<std::size_t>(y) * columns_ + x].push_back(i);
    }
  }
  cell_start_.assign(cells.size() + 1, 0);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(cells[c].size());
    cell_segments_.insert(cell_segments_.end(), cells[c].begin(), cells[c].end());
  }
}

bool MapRayCaster::nearest(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                           const std::uint32_t* candidates, std::size_t count, double t_max, double* t_hit,
                           std::uint32_t* which) const {
  bool found = false;
  for (std::size_t k = 0; k < count; ++k) {
    const Segment2& s = segments_[candidates[k]];
    const Eigen::Vector2d e = s.to_m - s.from_m;
    const double denominator = cross(direction, e);
    if (std::abs(denominator) < 1e-15) continue;  // parallel: grazing rays see the neighbouring edges
    const Eigen::Vector2d w = s.from_m - origin;
    const double t = cross(w, e) / denominator;    // along the ray
    const double u = cross(w, direction) / denominator;  // along the segment
    if (t < 0.0 || t > t_max || u < 0.0 || u > 1.0) continue;
    if (!found || t < *t_hit) {
      *t_hit = t;
      *which = candidates[k];
      found = true;
    }
  }
  return found;
}

RayHit MapRayCaster::make_hit(const Eigen::Vector2d& direction, double t, std::uint32_t segment) const {
  const Eigen::Vector2d e = (segments_[segment].to_m - segments_[segment].from_m).normalized();
  RayHit hit;
  hit.hit = true;
  hit.distance_m = t;
  // |cos φ| = |direction · normal| = |direction × edge|.
  const double cos_incidence = cross(direction, e);
  hit.incidence_rad = std::acos(std::min(1.0, std::abs(cos_incidence)));
  // The normal (−e_y, e_x) or its opposite, whichever faces the ray's origin.
  hit.normal_rad = cos_incidence > 0.0 ? std::atan2(e.x(), -e.y()) : std::atan2(-e.x(), e.y());
  return hit;
}

RayHit MapRayCaster::cast_every_segment(const Eigen::Vector2d& origin_m, double angle_rad, double range_m) const {
  const Eigen::Vector2d direction(std::cos(angle_rad), std::sin(angle_rad));
  std::vector<std::uint32_t> all(segments_.size());
  std::iota(all.begin(), all.end(), 0u);
  double t = 0.0;
  std::uint32_t which = 0;
  if (nearest(origin_m, direction, all.data(), all.size(), range_m, &t, &which)) return make_hit(direction, t, which);
  return {false, range_m, 0.0};
}

RayHit MapRayCaster::cast(const Eigen::Vector2d& origin_m, double angle_rad, double range_m) const {
  const Eigen::Vector2d direction(std::cos(angle_rad), std::sin(angle_rad));
  double t = 0.0;
  std::uint32_t segment = 0;
  if (first_hit(origin_m, direction, range_m, &t, &segment)) return make_hit(direction, t, segment);
  return {false, range_m, 0.0};
}

bool MapRayCaster::first_hit(const Eigen::Vector2d& origin_m, const Eigen::Vector2d& direction, double range_m,
                             double* t_hit, std::uint32_t* segment) const {
  if (segments_.empty()) return false;
  // Clip the ray to the grid (slab method), so a ray from outside still works.
  const Eigen::Vector2d grid_max = grid_min_m_ + cell_m_ * Eigen::Vector2d(columns_, rows_);
  double t_enter = 0.0, t_leave = range_m;
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(direction(axis)) < 1e-300) {
      if (origin_m(axis) < grid_min_m_(axis) || origin_m(axis) > grid_max(axis)) return false;
      continue;
    }
    double t0 = (grid_min_m_(axis) - origin_m(axis)) / direction(axis);
    double t1 = (grid_max(axis) - origin_m(axis)) / direction(axis);
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_leave = std::min(t_leave, t1);
  }
  if (t_enter > t_leave) return false;
  // Amanatides-Woo: step cell to cell along the ray.
  const Eigen::Vector2d start = (origin_m + t_enter * direction - grid_min_m_) / cell_m_;
  int cx = std::clamp(static_cast<int>(std::floor(start.x())), 0, columns_ - 1);
  int cy = std::clamp(static_cast<int>(std::floor(start.y())), 0, rows_ - 1);
  const int step_x = direction.x() >= 0.0 ? 1 : -1, step_y = direction.y() >= 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double delta_x = direction.x() != 0.0 ? cell_m_ / std::abs(direction.x()) : inf;
  const double delta_y = direction.y() != 0.0 ? cell_m_ / std::abs(direction.y()) : inf;
  const double next_x_m = grid_min_m_.x() + (cx + (step_x > 0 ? 1 : 0)) * cell_m_;
  const double next_y_m = grid_min_m_.y() + (cy + (step_y > 0 ? 1 : 0)) * cell_m_;
  double t_next_x = direction.x() != 0.0 ? (next_x_m - origin_m.x()) / direction.x() : inf;
  double t_next_y = direction.y() != 0.0 ? (next_y_m - origin_m.y()) / direction.y() : inf;
  double best_t = inf;
  std::uint32_t best = 0;
  while (cx >= 0 && cy >= 0 && cx < columns_ && cy < rows_) {
    const std::size_t cell = static_cast<std::size_t>(cy) * columns_ + cx;
    double t = 0.0;
    std::uint32_t which = 0;
    if (nearest(origin_m, direction, &cell_segments_[cell_start_[cell]], cell_start_[cell + 1] - cell_start_[cell],
                range_m, &t, &which) &&
        t < best_t) {
      best_t = t;
      best = which;
    }
    const double t_cell_exit = std::min(t_next_x, t_next_y);
    // A hit found so far that lies before this cell's exit cannot be beaten.
    if (best_t <= t_cell_exit || t_cell_exit > t_leave) break;
    if (t_next_x < t_next_y) {
      t_next_x += delta_x;
      cx += step_x;
    } else {
      t_next_y += delta_y;
      cy += step_y;
    }
  }
  if (!(best_t <= range_m)) return false;
  *t_hit = best_t;
  *segment = best;
  return true;
}

}  // namespace driftlab
