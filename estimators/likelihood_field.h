// SPDX-License-Identifier: Apache-2.0
// The likelihood field of a laser (Thrun, Burgard and Fox, Probabilistic
// Robotics, §6.4; AMCL's likelihood_field model): a beam's endpoint is
// scored by its distance d to the nearest obstacle, log(z_hit·N(d; 0, σ²) +
// z_rand/z_max), with d capped at max_distance. d is exact at every cell
// centre: the distance to the nearest obstacle's surface, found through a
// distance transform of the obstacles rasterized on the grid (exact
// Euclidean, Felzenszwalb and Huttenlocher's two passes, which also say
// which obstacle cell is nearest) and then measured to the rectangles
// around that cell. Inside an obstacle, d is the depth to its surface (to
// the outline of the obstacles taken together, obstacle_outline.h), so a
// beam's endpoint past a face costs as much as one short of it: with 0
// inside, the score's peak at the true pose would be a plateau on each
// wall's side, and a pose that pushes endpoints into walls would go
// unpunished. The field keeps a cell's score ℓ(d) as its signed root,
// r = ±√(ℓ(0) − ℓ(d)), negative where the centre lies inside an obstacle:
// scoring a beam is a bilinear read of four neighbouring cells' roots and
// ℓ(0) − r². No ray is cast.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "estimators/laser_beam_model.h"
#include "estimators/laser_model_settings.h"
#include "estimators/map2d.h"

namespace driftlab {

class LikelihoodField {
 public:
  static constexpr std::size_t kMostCells = 100'000'000;  // 400 MB of floats

  // `model`'s z_hit, z_rand, σ and z_max (its short and max parts do not
  // apply: the field scores endpoints). std::invalid_argument for an empty
  // map, a cell ≤ 0 or more than kMostCells cells.
  LikelihoodField(const Map2D& map, const LaserBeamModelParameters& model, const LikelihoodFieldSettings& settings);

  // The log-likelihood of a beam ending at (x, y) in the map frame: the
  // signed roots of the four cell centres around it interpolated
  // bilinearly, and ℓ(0) less the square. Near a face the root is linear in
  // the signed distance (ℓ is quadratic in d there), so its read puts the
  // face where it is. Reading the score itself bilinearly would flatten its
  // peak at every face on a cell line: the centres either side are equally
  // far from it, so the read would be level for half a cell each side, and
  // the endpoints of a pose a centimetre off would score as the true
  // pose's. (A nearest-cell read would bias the filter by up to half a
  // cell.) Past the field's edge, that of the capped distance.
  double log_likelihood(double x_m, double y_m) const { return lookup().log_likelihood(x_m, y_m); }

  // What the read needs, for loops that read many (likelihood_field_batch.h).
  struct Lookup {
    const float* table;  // the signed root a cell, row-major, `columns` a row
    int columns;
    double inverse_cell_m;
    double centre_x, centre_y;  // the first cell centre, in cells (origin/cell + ½)
    double last_x, last_y;      // the last cell centre with a neighbour beyond, in cells from the first
    double peak_log_likelihood;  // ℓ(0)
    double far_log_likelihood;

    // Each vector path of the batch does these operations in this order
    // (the row differences in float, the rest in double): the same bits.
    double log_likelihood(double x_m, double y_m) const {
      const double fx = x_m * inverse_cell_m - centre_x, fy = y_m * inverse_cell_m - centre_y;
      if (!(fx >= 0.0 && fy >= 0.0 && fx < last_x && fy < last_y)) return far_log_likelihood;
      const auto x = static_cast<int>(fx), y = static_cast<int>(fy);
      const double tx = fx - x, ty = fy - y;
      const float* row = table + (y * columns + x);
      const float* next = row + columns;
      const double below = row[0] + tx * (row[1] - row[0]), above = next[0] + tx * (next[1] - next[0]);
      const double root = below + ty * (above - below);
      return peak_log_likelihood - root * root;
    }
  };
  Lookup lookup() const {
    return {table_.data(), columns_, inverse_cell_m_, centre_x_, centre_y_, last_x_, last_y_, peak_log_likelihood_,
            far_log_likelihood_};
  }
  // The distance (m) from the centre of a point's cell to the nearest
  // obstacle's surface (inside one, its depth), capped at max_distance;
  // infinite past the field's edge.
  double distance_m(double x_m, double y_m) const;
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  std::size_t bytes() const { return table_.size() * sizeof(float) + distance_.size() * sizeof(float); }

 private:
  // Felzenszwalb and Huttenlocher's two passes over a grid of this field's
  // size: 0 cells stay, +∞ cells get the squared distance (cells²) to the nearest 0.
  void squared_grid_distances(std::vector<float>* cells) const;
  // distance_'s cells inside an obstacle (0) get their depth, capped.
  void measure_depths(const Map2D& map, double max_distance_m);

  double origin_x_m_ = 0.0, origin_y_m_ = 0.0, cell_m_ = 0.05, inverse_cell_m_ = 20.0;
  int columns_ = 0, rows_ = 0;
  double peak_log_likelihood_ = 0.0, far_log_likelihood_ = 0.0;
  // For the lookup (Lookup's fields).
  double centre_x_ = 0.0, centre_y_ = 0.0, last_x_ = 0.0, last_y_ = 0.0;
  std::vector<float> table_;     // signed root of the score a cell: negative where the centre lies inside an obstacle
  std::vector<float> distance_;  // capped distance a cell, m
};

}  // namespace driftlab
