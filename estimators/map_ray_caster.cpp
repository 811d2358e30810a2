// SPDX-License-Identifier: Apache-2.0
#include "estimators/map_ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace driftlab {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Where the ray from `origin` along `direction` meets the line of segment
// s: t along the ray, u along the segment (on it for u in [0, 1]); false
// when they are parallel (grazing rays see the neighbouring edges). One
// expression for every caller, so that their answers agree bit for bit.
bool meet(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, const Segment2& s, double* t, double* u) {
  const Eigen::Vector2d e = s.to_m - s.from_m;
  const double denominator = cross(direction, e);
  if (std::abs(denominator) < 1e-15) return false;
  const Eigen::Vector2d w = s.from_m - origin;
  *t = cross(w, e) / denominator;
  *u = cross(w, direction) / denominator;
  return true;
}

// atan2(y, x) in [0, 2π) within 0.004 rad (atan z ≈ z·π/4 + 0.273·z·(1 − z)
// on [0, 1], by octant): only to bound a span that gets a margin.
double coarse_angle(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool steep = ay > ax;
  const double z = steep ? ax / ay : ay / ax;
  double angle = z * (0.25 * M_PI) + 0.273 * z * (1.0 - z);
  if (steep) angle = 0.5 * M_PI - angle;
  if (x < 0.0) angle = M_PI - angle;
  if (y < 0.0) angle = 2.0 * M_PI - angle;
  return angle;
}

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
    double t = 0.0, u = 0.0;
    if (!meet(origin, direction, segments_[candidates[k]], &t, &u)) continue;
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

std::vector<Eigen::Vector2d> MapRayCaster::circle_directions(int n) {
  std::vector<Eigen::Vector2d> circle;
  const double step_rad = 2.0 * M_PI / n;
  for (int k = 0; k < n; ++k) circle.emplace_back(std::cos(k * step_rad), std::sin(k * step_rad));
  return circle;
}

void MapRayCaster::segments_within(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m, double range_m,
                                   std::vector<std::uint32_t>* segments) const {
  segments->clear();
  const double reach_m2 = range_m * range_m * (1.0 + 1e-9) + 1e-12;
  for (std::uint32_t i = 0; i < segments_.size(); ++i) {
    const Segment2& s = segments_[i];
    // The gap between the two boxes along each axis (0 where they overlap).
    const double gap_x = std::max({0.0, std::min(s.from_m.x(), s.to_m.x()) - hi_m.x(), lo_m.x() - std::max(s.from_m.x(), s.to_m.x())});
    const double gap_y = std::max({0.0, std::min(s.from_m.y(), s.to_m.y()) - hi_m.y(), lo_m.y() - std::max(s.from_m.y(), s.to_m.y())});
    if (gap_x * gap_x + gap_y * gap_y <= reach_m2) segments->push_back(i);
  }
}

void MapRayCaster::first_hits_around(const Eigen::Vector2d& origin_m, const std::vector<Eigen::Vector2d>& circle,
                                     double range_m, const std::vector<std::uint32_t>* candidates,
                                     std::vector<CircleHit>* hits) const {
  const int n = static_cast<int>(circle.size());
  hits->assign(circle.size(), CircleHit{});
  if (n == 0) return;
  std::vector<double> second_t(circle.size(), std::numeric_limits<double>::infinity());
  std::vector<double> hit_u(circle.size(), 0.5);  // along the nearest hit's segment
  const double step_rad = 2.0 * M_PI / n;
  // The span's ends are coarse_angle()'s: 0.01 rad more each side keeps
  // every ray that can meet the segment.
  constexpr double kMargin_rad = 0.01;
  const double reach_m2 = range_m * range_m * (1.0 + 1e-9) + 1e-12;
  const std::size_t candidate_count = candidates ? candidates->size() : segments_.size();
  for (std::size_t c = 0; c < candidate_count; ++c) {
    const std::uint32_t i = candidates ? (*candidates)[c] : static_cast<std::uint32_t>(c);
    const Segment2& s = segments_[i];
    const Eigen::Vector2d a = s.from_m - origin_m, b = s.to_m - origin_m, e = s.to_m - s.from_m;
    // Nothing farther than the range can be hit within it.
    const double length2 = e.squaredNorm();
    const double along = length2 > 0.0 ? std::clamp(-a.dot(e) / length2, 0.0, 1.0) : 0.0;
    const double distance_m2 = (a + along * e).squaredNorm();
    if (distance_m2 > reach_m2) continue;
    // The rays the segment spans as seen from the origin: the arc from a to b
    // counterclockwise when b lies left of a. With the origin on or near the
    // segment's line the arc is 0 or π wide, and on or within a micrometre
    // of the segment its ends' directions are rounding: every ray is tried.
    int first = 0, count = n;
    const double area = cross(a, b);
    if (distance_m2 > 1e-12 && std::abs(area) > 1e-9 * std::sqrt(a.squaredNorm() * b.squaredNorm())) {
      double start = coarse_angle(a.y(), a.x()), end = coarse_angle(b.y(), b.x());
      if (area < 0.0) std::swap(start, end);
      double span = end - start;
      if (span < 0.0) span += 2.0 * M_PI;
      // Rays first .. last, at or within the widened span's ends.
      const double from_steps = (start - kMargin_rad) / step_rad;
      first = static_cast<int>(std::ceil(from_steps));
      count = std::min(n, static_cast<int>(std::floor(from_steps + (span + 2.0 * kMargin_rad) / step_rad)) - first + 1);
      first = (first % n + n) % n;
    }
    for (int j = 0; j < count; ++j) {
      const int k = first + j < n ? first + j : first + j - n;
      double t = 0.0, u = 0.0;
      if (!meet(origin_m, circle[static_cast<std::size_t>(k)], s, &t, &u)) continue;
      if (t < 0.0 || t > range_m || u < 0.0 || u > 1.0) continue;
      CircleHit& hit = (*hits)[static_cast<std::size_t>(k)];
      double& second = second_t[static_cast<std::size_t>(k)];
      if (!hit.hit || t < hit.t) {
        second = hit.hit ? hit.t : second;
        hit = {true, t, i};
        hit_u[static_cast<std::size_t>(k)] = u;
      } else if (t < second) {
        second = t;
      }
    }
  }
  // Where the walk's cells could decide the answer, ask the walk: two hits
  // within rounding of each other (a corner, an edge drawn twice), whose
  // order in the grid picks one; a hit within rounding of its segment's end
  // (a ray grazing along a wall, a corner) or of the range, where which cell
  // a rounding puts it in decides whether the walk tests it at all.
  constexpr double kRounding = 1e-9;
  for (std::size_t k = 0; k < circle.size(); ++k) {
    CircleHit& hit = (*hits)[k];
    if (hit.hit && (second_t[k] - hit.t <= kRounding * (1.0 + hit.t) || hit_u[k] <= kRounding ||
                    hit_u[k] >= 1.0 - kRounding || hit.t >= range_m * (1.0 - kRounding))) {
      hit.hit = first_hit(origin_m, circle[k], range_m, &hit.t, &hit.segment);
    }
  }
}

}  // namespace driftlab
