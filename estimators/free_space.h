// SPDX-License-Identifier: Apache-2.0
// Where the robot can be, on a grid over the map: the cells enclosed by the
// map's walls (not reachable from outside its bounding box) and, among them,
// the free ones, whose centres lie outside every obstacle and at least a
// clearance (the robot's radius) from every surface. Global localization
// spreads its samples uniformly over the free cells (§5.1's uniform prior
// "over the space of poses"); the sonar cone table covers the enclosed ones.
// A map that encloses nothing (an open floor) counts its whole bounding box.
// A cell whose centre lies in a region the map does not know is never free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimators/map2d.h"
#include "estimators/pose2.h"
#include "estimators/random_stream.h"

namespace driftlab {

class FreeSpace {
 public:
  // About 17 bytes a cell while building: 1.7 GB at most.
  static constexpr std::size_t kMostCells = 100'000'000;

  // The cells of the grid the constructor lays over `map` (0 for an empty map).
  static double cells_over(const Map2D& map, double cell_m);

  // `cell_m` > 0, `clearance_m` ≥ 0, at most kMostCells cells over the map's
  // bounds (std::invalid_argument otherwise).
  FreeSpace(const Map2D& map, double cell_m = 0.05, double clearance_m = 0.2);

  double cell_m() const { return cell_m_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  const Eigen::Vector2d& origin_m() const { return origin_m_; }
  // The cell holding a point, or -1 outside the grid. Inline: a filter asks it of every sample.
  std::int64_t cell_of(const Eigen::Vector2d& p_map_m) const {
    const double fx = (p_map_m.x() - origin_m_.x()) / cell_m_, fy = (p_map_m.y() - origin_m_.y()) / cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return -1;
    return static_cast<std::int64_t>(fy) * columns_ + static_cast<std::int64_t>(fx);
  }
  Eigen::Vector2d cell_center(std::int64_t cell) const;
  bool enclosed(std::int64_t cell) const { return cell >= 0 && enclosed_[static_cast<std::size_t>(cell)]; }
  bool free(std::int64_t cell) const { return cell >= 0 && free_[static_cast<std::size_t>(cell)]; }
  // The cell's centre lies inside a wall or a box.
  bool solid(std::int64_t cell) const { return cell >= 0 && solid_[static_cast<std::size_t>(cell)]; }
  bool is_free(const Eigen::Vector2d& p_map_m) const { return free(cell_of(p_map_m)); }
  std::size_t free_cell_count() const { return free_cells_.size(); }
  double free_area_m2() const { return static_cast<double>(free_cells_.size()) * cell_m_ * cell_m_; }
  // A pose uniform over the free area (a free cell, then a point within it)
  // and over headings (-π, π]. Needs at least one free cell.
  Pose2 sample_pose(RandomStream& random) const;

 private:
  double cell_m_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();  // the grid's lower-left corner
  int columns_ = 0, rows_ = 0;
  std::vector<bool> solid_;
  std::vector<bool> enclosed_;
  std::vector<bool> free_;
  std::vector<std::int64_t> free_cells_;
};

}  // namespace driftlab
