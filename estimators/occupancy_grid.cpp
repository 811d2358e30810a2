// SPDX-License-Identifier: Apache-2.0
#include "estimators/occupancy_grid.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace driftlab {

namespace {

// The multiple of `step` at or below `value`, forgiving the last bits a
// division leaves (-10.05 / 0.05 is -201.00000000000003).
long long cells_below(double value, double step) { return static_cast<long long>(std::floor(value / step + 1e-9)); }
long long cells_above(double value, double step) { return static_cast<long long>(std::ceil(value / step - 1e-9)); }

}  // namespace

OccupancyGrid::OccupancyGrid(int columns, int rows, double resolution_m, const Pose2& origin,
                             std::vector<CellState> cells)
    : columns_(columns), rows_(rows), resolution_m_(resolution_m), origin_(origin), cells_(std::move(cells)) {
  if (columns < 1 || rows < 1) throw std::invalid_argument("occupancy grid: needs at least one column and one row");
  if (static_cast<double>(columns) * static_cast<double>(rows) > static_cast<double>(kMostCells)) {
    throw std::invalid_argument("occupancy grid: " + std::to_string(columns) + " x " + std::to_string(rows) +
                                " cells; at most 1e8");
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("occupancy grid: the resolution must be > 0");
  }
  if (cells_.size() != static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows)) {
    throw std::invalid_argument("occupancy grid: " + std::to_string(cells_.size()) + " cells given for " +
                                std::to_string(columns) + " x " + std::to_string(rows));
  }
}

bool OccupancyGrid::cell_of(const Eigen::Vector2d& p_map_m, int* column, int* row) const {
  const double c = std::cos(origin_.theta_rad), s = std::sin(origin_.theta_rad);
  const double dx = p_map_m.x() - origin_.x_m, dy = p_map_m.y() - origin_.y_m;
  const double fx = (c * dx + s * dy) / resolution_m_, fy = (-s * dx + c * dy) / resolution_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return false;
  *column = static_cast<int>(fx);
  *row = static_cast<int>(fy);
  return true;
}

Eigen::Vector2d OccupancyGrid::cell_center(int column, int row) const {
  const double c = std::cos(origin_.theta_rad), s = std::sin(origin_.theta_rad);
  const double gx = (column + 0.5) * resolution_m_, gy = (row + 0.5) * resolution_m_;
  return {origin_.x_m + c * gx - s * gy, origin_.y_m + s * gx + c * gy};
}

std::vector<GridBlock> OccupancyGrid::blocks(CellState state, std::size_t most_blocks) const {
  std::vector<GridBlock> out;
  std::vector<bool> covered(cells_.size(), false);
  const auto index = [&](int column, int row) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(column);
  };
  const auto open = [&](int column, int row) { return !covered[index(column, row)] && at(column, row) == state; };
  for (int row = 0; row < rows_; ++row) {
    for (int column = 0; column < columns_; ++column) {
      if (!open(column, row)) continue;
      GridBlock block{column, row, 1, 1};
      while (block.column + block.columns < columns_ && open(block.column + block.columns, row)) ++block.columns;
      for (bool grows = true; grows && block.row + block.rows < rows_;) {
        for (int x = block.column; x < block.column + block.columns && grows; ++x) grows = open(x, block.row + block.rows);
        if (grows) ++block.rows;
      }
      for (int y = block.row; y < block.row + block.rows; ++y) {
        for (int x = block.column; x < block.column + block.columns; ++x) covered[index(x, y)] = true;
      }
      if (out.size() == most_blocks) {
        throw std::length_error("occupancy grid: its " + std::string(state == CellState::kOccupied ? "occupied" : state == CellState::kFree ? "free" : "unknown") +
                                " cells make more than " + std::to_string(most_blocks) + " blocks (a noisy grid: clean it or coarsen it)");
      }
      out.push_back(block);
    }
  }
  return out;
}

MapRectangle OccupancyGrid::rectangle(const GridBlock& block) const {
  const double c = std::cos(origin_.theta_rad), s = std::sin(origin_.theta_rad);
  const double gx = (block.column + 0.5 * block.columns) * resolution_m_;
  const double gy = (block.row + 0.5 * block.rows) * resolution_m_;
  MapRectangle r;
  r.center_m = {origin_.x_m + c * gx - s * gy, origin_.y_m + s * gx + c * gy};
  r.half_extents_m = {0.5 * block.columns * resolution_m_, 0.5 * block.rows * resolution_m_};
  r.yaw_rad = origin_.theta_rad;
  return r;
}

Map2D OccupancyGrid::to_map() const {
  Map2D map;
  for (const GridBlock& block : blocks(CellState::kOccupied)) map.add_rectangle(rectangle(block));
  for (const GridBlock& block : blocks(CellState::kUnknown)) map.add_unknown(rectangle(block));
  return map;
}

OccupancyGrid OccupancyGrid::from_map(const Map2D& map, double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("occupancy grid: the resolution must be > 0");
  }
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) throw std::invalid_argument("occupancy grid: the map has no obstacle to rasterize");
  const long long x0 = cells_below(lo.x(), resolution_m) - 1, y0 = cells_below(lo.y(), resolution_m) - 1;
  const long long x1 = cells_above(hi.x(), resolution_m) + 1, y1 = cells_above(hi.y(), resolution_m) + 1;
  const double columns = static_cast<double>(x1 - x0), rows = static_cast<double>(y1 - y0);
  if (!(columns * rows <= static_cast<double>(kMostCells))) {
    throw std::invalid_argument("occupancy grid: the map needs " + std::to_string(columns * rows) + " cells of " +
                                std::to_string(resolution_m) + " m; at most 1e8");
  }
  const int nx = static_cast<int>(columns), ny = static_cast<int>(rows);
  // Rounded to the nanometre, so the origin reads as it is written (-10.1, not -10.100000000000001).
  const auto on_grid = [&](long long cells) { return std::round(static_cast<double>(cells) * resolution_m * 1e9) / 1e9; };
  const Pose2 origin{on_grid(x0), on_grid(y0), 0.0};
  std::vector<CellState> cells(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), CellState::kFree);
  OccupancyGrid grid(nx, ny, resolution_m, origin, std::move(cells));
  auto& state = grid.cells_;
  // Each rectangle marks the cells whose centres it covers (only those near it are visited).
  const auto mark = [&](const MapRectangle& r, CellState value) {
    const double reach = r.half_extents_m.norm();
    const int cx0 = std::max(0, static_cast<int>(std::floor((r.center_m.x() - reach - origin.x_m) / resolution_m)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((r.center_m.y() - reach - origin.y_m) / resolution_m)));
    const int cx1 = std::min(nx - 1, static_cast<int>(std::floor((r.center_m.x() + reach - origin.x_m) / resolution_m)));
    const int cy1 = std::min(ny - 1, static_cast<int>(std::floor((r.center_m.y() + reach - origin.y_m) / resolution_m)));
    for (int y = cy0; y <= cy1; ++y) {
      for (int x = cx0; x <= cx1; ++x) {
        CellState& cell = state[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)];
        if (cell != CellState::kOccupied && r.contains(grid.cell_center(x, y))) cell = value;
      }
    }
  };
  for (const MapRectangle& r : map.rectangles()) mark(r, CellState::kOccupied);
  for (const MapRectangle& r : map.unknown()) mark(r, CellState::kUnknown);
  // The outside: flooded from the border, side to side, around occupied cells.
  std::vector<std::size_t> stack;
  for (int x = 0; x < nx; ++x) {
    stack.push_back(static_cast<std::size_t>(x));
    stack.push_back(static_cast<std::size_t>(ny - 1) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x));
  }
  for (int y = 0; y < ny; ++y) {
    stack.push_back(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx));
    stack.push_back(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(nx - 1));
  }
  std::vector<bool> reached(state.size(), false);
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    if (reached[c] || state[c] == CellState::kOccupied) continue;
    reached[c] = true;
    state[c] = CellState::kUnknown;
    const std::size_t x = c % static_cast<std::size_t>(nx), y = c / static_cast<std::size_t>(nx);
    if (x > 0) stack.push_back(c - 1);
    if (x + 1 < static_cast<std::size_t>(nx)) stack.push_back(c + 1);
    if (y > 0) stack.push_back(c - static_cast<std::size_t>(nx));
    if (y + 1 < static_cast<std::size_t>(ny)) stack.push_back(c + static_cast<std::size_t>(nx));
  }
  return grid;
}

}  // namespace driftlab
