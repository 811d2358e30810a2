// SPDX-License-Identifier: Apache-2.0
#include "estimators/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>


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

  // Obstacle cells: those whose centres lie inside an obstacle, and those a
  // thin obstacle passes through, whose centres it may miss: the cells each
  // rectangle's midline along its longer side crosses, found by sampling it
  // at 1/64 of a cell between its ends, never on them (a tip shorter than
  // that may go unmarked). Not its outline: a face lying on a cell line would
  // mark the cell beyond it, outside the obstacle, so +x and +y faces would
  // read a cell further out than -x and -y faces. Where an obstacle is a cell
  // thick or more, its midline's cells are among those whose centres it holds.
  distance_.assign(cells, std::numeric_limits<float>::infinity());
  const auto mark = [&](double x, double y) {
    const double fx = (x - origin_x_m_) * inverse_cell_m_, fy = (y - origin_y_m_) * inverse_cell_m_;
    if (fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_) {
      distance_[static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(fx)] = 0.0f;
    }
  };
  for (const MapRectangle& r : map.rectangles()) {
    const bool along_x = r.half_extents_m.x() >= r.half_extents_m.y();
    const double half_length = along_x ? r.half_extents_m.x() : r.half_extents_m.y();
    const double yaw = r.yaw_rad + (along_x ? 0.0 : M_PI / 2.0);
    const Eigen::Vector2d half(half_length * std::cos(yaw), half_length * std::sin(yaw));
    const int steps = std::max(1, static_cast<int>(std::ceil(128.0 * half_length / cell_m_)));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector2d p = r.center_m - half + 2.0 * half * ((k + 0.5) / steps);
      mark(p.x(), p.y());
    }
  }
  for (const MapRectangle& r : map.rectangles()) {
    const double reach = r.half_extents_m.norm();
    const int x0 = std::max(0, static_cast<int>((r.center_m.x() - reach - origin_x_m_) * inverse_cell_m_));
    const int y0 = std::max(0, static_cast<int>((r.center_m.y() - reach - origin_y_m_) * inverse_cell_m_));
    const int x1 = std::min(columns_ - 1, static_cast<int>((r.center_m.x() + reach - origin_x_m_) * inverse_cell_m_));
    const int y1 = std::min(rows_ - 1, static_cast<int>((r.center_m.y() + reach - origin_y_m_) * inverse_cell_m_));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d centre(origin_x_m_ + (x + 0.5) * cell_m_, origin_y_m_ + (y + 0.5) * cell_m_);
        if (r.contains(centre)) distance_[static_cast<std::size_t>(y) * columns_ + x] = 0.0f;
      }
    }
  }
  // Squared distances in cells: columns, then rows.
  const std::size_t longest = static_cast<std::size_t>(std::max(columns_, rows_));
  std::vector<double> d(longest), z(longest + 1);
  std::vector<int> v(longest);
  for (int x = 0; x < columns_; ++x) squared_distance_pass(&distance_[static_cast<std::size_t>(x)], rows_, columns_, d, v, z);
  for (int y = 0; y < rows_; ++y) squared_distance_pass(&distance_[static_cast<std::size_t>(y) * columns_], columns_, 1, d, v, z);

  const double sigma = model.sigma_hit_m, z_max = model.range_max_m;
  const auto log_p = [&](double distance) {
    return std::log(model.z_hit * std::exp(-0.5 * distance * distance / (sigma * sigma)) + model.z_rand / z_max);
  };
  table_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const double distance = std::min(settings.max_distance_m, std::sqrt(static_cast<double>(distance_[c])) * cell_m_);
    distance_[c] = static_cast<float>(distance);
    table_[c] = static_cast<float>(log_p(distance));
  }
  far_log_likelihood_ = log_p(settings.max_distance_m);
}

double LikelihoodField::distance_m(double x_m, double y_m) const {
  const double fx = (x_m - origin_x_m_) * inverse_cell_m_, fy = (y_m - origin_y_m_) * inverse_cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return std::numeric_limits<double>::infinity();
  return distance_[static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(fx)];
}

}  // namespace driftlab
