// SPDX-License-Identifier: Apache-2.0
// An occupancy grid, the way SLAM tools and ROS's map_server keep a building:
// square cells, each free, occupied or unknown. Row 0 is the bottom row and
// rows grow along the grid's y axis (nav_msgs/OccupancyGrid's order); the
// grid's lower-left corner sits at `origin` in the map frame, turned by the
// origin's yaw.
//
// The estimators and the simulator do not read the grid cell by cell: its
// occupied cells become obstacle rectangles (merged blocks of cells) and its
// unknown cells unknown regions of a Map2D, so ray casting, free space, the
// sonar cone table and the Bullet walls all come from the same rectangles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimators/map2d.h"
#include "estimators/pose2.h"

namespace driftlab {

enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

// Cells [column, column + columns) × [row, row + rows) of a grid.
struct GridBlock {
  int column = 0;
  int row = 0;
  int columns = 0;
  int rows = 0;
};

class OccupancyGrid {
 public:
  // As many cells as the free-space grid may hold (FreeSpace::kMostCells).
  static constexpr std::size_t kMostCells = 100'000'000;

  OccupancyGrid() = default;
  // `cells` row by row from the bottom, columns × rows of them; columns and
  // rows ≥ 1, at most kMostCells cells; resolution > 0 and finite
  // (std::invalid_argument otherwise).
  OccupancyGrid(int columns, int rows, double resolution_m, const Pose2& origin, std::vector<CellState> cells);

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  double resolution_m() const { return resolution_m_; }
  const Pose2& origin() const { return origin_; }
  CellState at(int column, int row) const {
    return cells_[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(column)];
  }
  const std::vector<CellState>& cells() const { return cells_; }
  // The cell holding a map-frame point; false outside the grid.
  bool cell_of(const Eigen::Vector2d& p_map_m, int* column, int* row) const;
  Eigen::Vector2d cell_center(int column, int row) const;

  // The cells in `state`, merged into blocks by a greedy sweep: each block
  // starts at the lowest, then leftmost, cell not yet covered, grows along
  // its row as far as it can, then upwards while every cell of the next row
  // under it is in `state` and uncovered. The blocks cover exactly those
  // cells, and never overlap. More than `most_blocks` of them is a
  // std::length_error (a noisy grid would otherwise become millions of boxes).
  std::vector<GridBlock> blocks(CellState state, std::size_t most_blocks = kMostBlocks) const;
  static constexpr std::size_t kMostBlocks = 250'000;
  // A block as a rectangle in the map frame.
  MapRectangle rectangle(const GridBlock& block) const;
  // The map the estimators see: the occupied blocks as obstacles and the
  // unknown blocks as unknown regions (at most kMostBlocks of each).
  Map2D to_map() const;

  // A map rasterized at `resolution_m`: a cell is occupied when its centre
  // lies inside an obstacle, unknown when it is reachable from the grid's
  // border without crossing an occupied cell (side to side), or lies in an
  // unknown region, and free otherwise. The grid is one cell larger than the
  // map's bounds all round, its corner on a multiple of the resolution, so a
  // map whose walls lie on cell boundaries round-trips exactly
  // (from_map(g.to_map(), g.resolution_m()) gives g's cells back).
  // std::invalid_argument for an empty map or more than kMostCells cells.
  static OccupancyGrid from_map(const Map2D& map, double resolution_m);

 private:
  int columns_ = 0, rows_ = 0;
  double resolution_m_ = 0.05;
  Pose2 origin_;
  std::vector<CellState> cells_;
};

}  // namespace driftlab
