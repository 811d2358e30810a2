// SPDX-License-Identifier: Apache-2.0
#include "estimators/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "estimators/box_buckets.h"
#include "estimators/obstacle_outline.h"


namespace driftlab {

namespace {

// One pass of the squared Euclidean distance transform over `f` (n values,
// every `stride` apart): the lower envelope of the parabolas at each sample
// (Felzenszwalb and Huttenlocher 2012, Algorithm 1).
void squared_distance_pass(float* f, std::size_t n, std::size_t stride, std::vector<double>& d, std::vector<int>& v,
                           std::vector<double>& z) {
  const double infinity = std::numeric_limits<double>::infinity();
  int k = -1;
  for (std::size_t q = 0; q < n; ++q) {
    const double fq = f[q * stride];
    if (!std::isfinite(fq)) continue;
    double s = -infinity;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      const double fp = f[static_cast<std::size_t>(p) * stride];
      s = ((fq + static_cast<double>(q) * q) - (fp + static_cast<double>(p) * p)) / (2.0 * (static_cast<double>(q) - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = static_cast<int>(q);
    z[static_cast<std::size_t>(k)] = k == 0 ? -infinity : s;
    z[static_cast<std::size_t>(k) + 1] = infinity;
  }
  if (k < 0) return;  // no finite value: all stay infinite
  int j = 0;
  for (std::size_t q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < static_cast<double>(q)) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    const double dq = static_cast<double>(q) - p;
    d[q] = dq * dq + f[static_cast<std::size_t>(p) * stride];
  }
  for (std::size_t q = 0; q < n; ++q) f[q * stride] = static_cast<float>(d[q]);
}

// The distance from a point to a rectangle: 0 inside or on it.
double distance_to(const MapRectangle& r, const Eigen::Vector2d& p_m) {
  const double c = std::cos(r.yaw_rad), s = std::sin(r.yaw_rad);
  const Eigen::Vector2d d = p_m - r.center_m;
  const double along = std::abs(c * d.x() + s * d.y()) - r.half_extents_m.x();
  const double across = std::abs(-s * d.x() + c * d.y()) - r.half_extents_m.y();
  return std::hypot(std::max(along, 0.0), std::max(across, 0.0));
}

// Each distance search files its boxes in square buckets of this many cells.
constexpr int kBucketCells = 16;

// The obstacle cells of a grid (0, the rest +∞): those whose centres lie
// inside an obstacle, and those a thin obstacle passes through, whose
// centres it may miss: the cells each rectangle's midline along its longer
// side crosses, found by sampling it every 1/64 of a cell between its ends,
// never on them (a tip shorter than that may go unmarked). Not its outline:
// a face lying on a cell line would mark the cell beyond it, outside the
// obstacle, so +x and +y faces would read a cell further out than -x and -y
// faces. Where an obstacle is a cell thick or more, its midline's cells are
// among those whose centres it holds.
// `centre_inside` says which cells' centres an obstacle holds.
std::vector<float> obstacle_cells(const Map2D& map, double origin_x_m, double origin_y_m, double cell_m, int columns,
                                  int rows, std::vector<std::uint8_t>* centre_inside) {
  std::vector<float> distance(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows),
                             std::numeric_limits<float>::infinity());
  centre_inside->assign(distance.size(), 0);
  const double inverse_cell_m = 1.0 / cell_m;
  const auto mark = [&](double x, double y) {
    const double fx = (x - origin_x_m) * inverse_cell_m, fy = (y - origin_y_m) * inverse_cell_m;
    if (fx >= 0.0 && fy >= 0.0 && fx < columns && fy < rows) {
      distance[static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(fx)] = 0.0f;
    }
  };
  for (const MapRectangle& r : map.rectangles()) {
    const bool along_x = r.half_extents_m.x() >= r.half_extents_m.y();
    const double half_length = along_x ? r.half_extents_m.x() : r.half_extents_m.y();
    const double yaw = r.yaw_rad + (along_x ? 0.0 : M_PI / 2.0);
    const Eigen::Vector2d half(half_length * std::cos(yaw), half_length * std::sin(yaw));
    const int steps = std::max(1, static_cast<int>(std::ceil(128.0 * half_length / cell_m)));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector2d p = r.center_m - half + 2.0 * half * ((k + 0.5) / steps);
      mark(p.x(), p.y());
    }
  }
  for (const MapRectangle& r : map.rectangles()) {
    const double reach = r.half_extents_m.norm();
    const int x0 = std::max(0, static_cast<int>((r.center_m.x() - reach - origin_x_m) * inverse_cell_m));
    const int y0 = std::max(0, static_cast<int>((r.center_m.y() - reach - origin_y_m) * inverse_cell_m));
    const int x1 = std::min(columns - 1, static_cast<int>((r.center_m.x() + reach - origin_x_m) * inverse_cell_m));
    const int y1 = std::min(rows - 1, static_cast<int>((r.center_m.y() + reach - origin_y_m) * inverse_cell_m));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d centre(origin_x_m + (x + 0.5) * cell_m, origin_y_m + (y + 0.5) * cell_m);
        if (!r.contains(centre)) continue;
        distance[static_cast<std::size_t>(y) * columns + x] = 0.0f;
        (*centre_inside)[static_cast<std::size_t>(y) * columns + x] = 1;
      }
    }
  }
  return distance;
}

}  // namespace

LikelihoodField::LikelihoodField(const Map2D& map, const LaserBeamModelParameters& model,
                                 const LikelihoodFieldSettings& settings)
    : cell_m_(settings.cell_m) {
  if (!(settings.cell_m > 0.0) || !std::isfinite(settings.cell_m)) throw std::invalid_argument("likelihood field: cell must be > 0");
  if (!(settings.max_distance_m > 0.0) || !(settings.margin_m >= 0.0)) {
    throw std::invalid_argument("likelihood field: max distance must be > 0 and the margin >= 0");
  }
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) throw std::invalid_argument("likelihood field: the map has no obstacle");
  lo -= Eigen::Vector2d::Constant(settings.margin_m);
  hi += Eigen::Vector2d::Constant(settings.margin_m);
  const double columns = std::ceil((hi.x() - lo.x()) / cell_m_), rows = std::ceil((hi.y() - lo.y()) / cell_m_);
  if (!(columns * rows <= static_cast<double>(kMostCells))) {
    throw std::invalid_argument("likelihood field: " + std::to_string(columns * rows) + " cells of " +
                                std::to_string(cell_m_) + " m over the map; at most 1e8");
  }
  columns_ = static_cast<int>(columns), rows_ = static_cast<int>(rows);
  origin_x_m_ = lo.x(), origin_y_m_ = lo.y(), inverse_cell_m_ = 1.0 / cell_m_;
  centre_x_ = origin_x_m_ * inverse_cell_m_ + 0.5, centre_y_ = origin_y_m_ * inverse_cell_m_ + 0.5;
  last_x_ = columns_ - 1, last_y_ = rows_ - 1;
  const std::size_t cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);

  std::vector<std::uint8_t> centre_inside;
  distance_ = obstacle_cells(map, origin_x_m_, origin_y_m_, cell_m_, columns_, rows_, &centre_inside);
  squared_grid_distances(&distance_);

  const double sigma = model.sigma_hit_m, z_max = model.range_max_m;
  const auto log_p = [&](double distance) {
    return std::log(model.z_hit * std::exp(-0.5 * distance * distance / (sigma * sigma)) + model.z_rand / z_max);
  };
  // The field's distance: from each cell centre to the nearest obstacle's
  // surface, exactly (inside one, below), not to the nearest obstacle cell's
  // centre, which lies up to half a cell inside the wall and would put each
  // face that much behind where it is. The grid's distance g to the nearest
  // obstacle cell bounds it: that cell's centre lies inside its obstacle, or
  // (a thin one's) within √½ of a cell of it, so the surface is at most
  // g + √½ cells away, and the rectangles measured are those whose bounding
  // boxes lie that near (or, where g is past max_distance by more than the
  // √½ + ½ cells a thin obstacle's cell can sit from its surface, none: the
  // distance is capped).
  const std::vector<MapRectangle>& rectangles = map.rectangles();
  BoxBuckets buckets(boxes_of(rectangles), {origin_x_m_, origin_y_m_}, kBucketCells * cell_m_,
                     columns_ / kBucketCells + 1, rows_ / kBucketCells + 1);
  table_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const double grid_m = std::sqrt(static_cast<double>(distance_[c])) * cell_m_;
    double distance = settings.max_distance_m;
    if (grid_m < settings.max_distance_m + 1.25 * cell_m_) {
      const Eigen::Vector2d centre(origin_x_m_ + (static_cast<double>(c % columns_) + 0.5) * cell_m_,
                                   origin_y_m_ + (static_cast<double>(c / columns_) + 0.5) * cell_m_);
      const double nearest = buckets.nearest(centre, grid_m + 0.75 * cell_m_,
                                             [&](std::size_t i) { return distance_to(rectangles[i], centre); });
      distance = std::min(settings.max_distance_m, nearest);
    }
    distance_[c] = static_cast<float>(distance);
  }
  measure_depths(map, settings.max_distance_m);
  // ℓ(0) − ℓ(d) ≥ 0, ℓ falling with d; its root is ∝ d near a face, where
  // ℓ is quadratic in d, and its sign says which side of the face.
  peak_log_likelihood_ = log_p(0.0);
  for (std::size_t c = 0; c < cells; ++c) {
    const double root = std::sqrt(std::max(0.0, peak_log_likelihood_ - log_p(distance_[c])));
    table_[c] = static_cast<float>(centre_inside[c] ? -root : root);
  }
  far_log_likelihood_ = log_p(settings.max_distance_m);
}

void LikelihoodField::squared_grid_distances(std::vector<float>* cells) const {
  // Columns, then rows.
  const std::size_t longest = static_cast<std::size_t>(std::max(columns_, rows_));
  std::vector<double> d(longest), z(longest + 1);
  std::vector<int> v(longest);
  float* f = cells->data();
  for (int x = 0; x < columns_; ++x) squared_distance_pass(f + x, rows_, columns_, d, v, z);
  for (int y = 0; y < rows_; ++y) squared_distance_pass(f + static_cast<std::size_t>(y) * columns_, columns_, 1, d, v, z);
}

void LikelihoodField::measure_depths(const Map2D& map, double max_distance_m) {
  // The grid's distance from each cell to the nearest cell outside every
  // obstacle bounds a centre's depth: the outline lies between the two.
  std::vector<float> outside(distance_.size());
  for (std::size_t c = 0; c < distance_.size(); ++c) {
    outside[c] = distance_[c] > 0.0f ? 0.0f : std::numeric_limits<float>::infinity();
  }
  squared_grid_distances(&outside);
  ObstacleOutline outline(map.rectangles(), {origin_x_m_, origin_y_m_}, kBucketCells * cell_m_,
                          columns_ / kBucketCells + 1, rows_ / kBucketCells + 1);
  for (std::size_t c = 0; c < distance_.size(); ++c) {
    if (distance_[c] > 0.0f) continue;
    const double bound = std::sqrt(static_cast<double>(outside[c])) * cell_m_;
    if (!(bound < max_distance_m)) {
      distance_[c] = static_cast<float>(max_distance_m);
      continue;
    }
    const Eigen::Vector2d centre(origin_x_m_ + (static_cast<double>(c % columns_) + 0.5) * cell_m_,
                                 origin_y_m_ + (static_cast<double>(c / columns_) + 0.5) * cell_m_);
    distance_[c] = static_cast<float>(std::min(max_distance_m, outline.nearest(centre, bound)));
  }
}

double LikelihoodField::distance_m(double x_m, double y_m) const {
  const double fx = (x_m - origin_x_m_) * inverse_cell_m_, fy = (y_m - origin_y_m_) * inverse_cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return std::numeric_limits<double>::infinity();
  return distance_[static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(fx)];
}

}  // namespace driftlab
