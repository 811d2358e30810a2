// SPDX-License-Identifier: Apache-2.0
#include "estimators/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <stdexcept>
#include <utility>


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

// The rectangles of a map filed by the square buckets of kBucketCells
// cells their bounding boxes touch, for the ones near a point.
class RectangleBuckets {
 public:
  static constexpr int kBucketCells = 16;

  RectangleBuckets(const std::vector<MapRectangle>& rectangles, const Eigen::Vector2d& origin_m, double cell_m, int columns,
                   int rows)
      : rectangles_(rectangles), origin_m_(origin_m), size_m_(kBucketCells * cell_m),
        columns_(columns / kBucketCells + 1), rows_(rows / kBucketCells + 1), buckets_(static_cast<std::size_t>(columns_) * rows_),
        visited_(rectangles.size(), 0) {
    for (std::size_t i = 0; i < rectangles.size(); ++i) {
      Eigen::Vector2d lo = rectangles[i].center_m, hi = lo;
      for (const Eigen::Vector2d& corner : rectangles[i].corners()) lo = lo.cwiseMin(corner), hi = hi.cwiseMax(corner);
      boxes_.push_back({lo, hi});
      for (int y = bucket(lo.y(), origin_m_.y(), rows_); y <= bucket(hi.y(), origin_m_.y(), rows_); ++y) {
        for (int x = bucket(lo.x(), origin_m_.x(), columns_); x <= bucket(hi.x(), origin_m_.x(), columns_); ++x) {
          buckets_[static_cast<std::size_t>(y) * columns_ + x].push_back(static_cast<int>(i));
        }
      }
    }
  }

  // The distance from p to the nearest rectangle, given that it is at most `bound`; `bound` when none is nearer.
  double nearest(const Eigen::Vector2d& p, double bound) {
    ++stamp_;
    double best = bound;
    for (int y = bucket(p.y() - bound, origin_m_.y(), rows_); y <= bucket(p.y() + bound, origin_m_.y(), rows_); ++y) {
      for (int x = bucket(p.x() - bound, origin_m_.x(), columns_); x <= bucket(p.x() + bound, origin_m_.x(), columns_); ++x) {
        for (const int i : buckets_[static_cast<std::size_t>(y) * columns_ + x]) {
          if (visited_[static_cast<std::size_t>(i)] == stamp_) continue;
          visited_[static_cast<std::size_t>(i)] = stamp_;
          const auto& [lo, hi] = boxes_[static_cast<std::size_t>(i)];
          const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()}), dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
          if (dx * dx + dy * dy >= best * best) continue;  // its box is no nearer
          best = std::min(best, distance_to(rectangles_[static_cast<std::size_t>(i)], p));
        }
      }
    }
    return best;
  }

 private:
  int bucket(double v, double origin, int count) const {
    return std::clamp(static_cast<int>(std::floor((v - origin) / size_m_)), 0, count - 1);
  }

  const std::vector<MapRectangle>& rectangles_;
  Eigen::Vector2d origin_m_;
  double size_m_;
  int columns_, rows_;
  std::vector<std::vector<int>> buckets_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_;
  std::vector<std::uint64_t> visited_;
  std::uint64_t stamp_ = 0;
};

// The obstacle cells of a grid (0, the rest +∞): those whose centres lie
// inside an obstacle, and those a thin obstacle passes through, whose
// centres it may miss: the cells each rectangle's midline along its longer
// side crosses, found by sampling it every 1/64 of a cell between its ends,
// never on them (a tip shorter than that may go unmarked). Not its outline:
// a face lying on a cell line would mark the cell beyond it, outside the
// obstacle, so +x and +y faces would read a cell further out than -x and -y
// faces. Where an obstacle is a cell thick or more, its midline's cells are
// among those whose centres it holds.
std::vector<float> obstacle_cells(const Map2D& map, double origin_x_m, double origin_y_m, double cell_m, int columns, int rows) {
  std::vector<float> distance(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows),
                             std::numeric_limits<float>::infinity());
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
        if (r.contains(centre)) distance[static_cast<std::size_t>(y) * columns + x] = 0.0f;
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

  distance_ = obstacle_cells(map, origin_x_m_, origin_y_m_, cell_m_, columns_, rows_);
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
  // The field's distance: from each cell centre to the nearest obstacle's
  // surface, exactly (0 inside one), not to the nearest obstacle cell's
  // centre, which lies up to half a cell inside the wall and would put each
  // face that much behind where it is. The grid's distance g to the nearest
  // obstacle cell bounds it: that cell's centre lies inside its obstacle, or
  // (a thin one's) within √½ of a cell of it, so the surface is at most
  // g + √½ cells away, and the rectangles measured are those whose bounding
  // boxes lie that near (or, where g is past max_distance by more than the
  // √½ + ½ cells a thin obstacle's cell can sit from its surface, none: the
  // distance is capped).
  RectangleBuckets buckets(map.rectangles(), {origin_x_m_, origin_y_m_}, cell_m_, columns_, rows_);
  table_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const double grid_m = std::sqrt(static_cast<double>(distance_[c])) * cell_m_;
    double distance = settings.max_distance_m;
    if (grid_m < settings.max_distance_m + 1.25 * cell_m_) {
      const Eigen::Vector2d centre(origin_x_m_ + (static_cast<double>(c % columns_) + 0.5) * cell_m_,
                                   origin_y_m_ + (static_cast<double>(c / columns_) + 0.5) * cell_m_);
      distance = std::min(settings.max_distance_m, buckets.nearest(centre, grid_m + 0.75 * cell_m_));
    }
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
