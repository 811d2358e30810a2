// SPDX-License-Identifier: Apache-2.0
// The 2-D map the estimators see: obstacle outlines in the map frame, as
// closed polygons (walls and boxes are rectangles), and the regions the map
// does not know (an occupancy grid's unknown cells): no obstacle there, but
// no pose either. Built from the same world
// description as the simulator's Bullet geometry (sim/model/world_map.h), so the
// two cannot disagree.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace driftlab {

struct Segment2 {
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d to_m = Eigen::Vector2d::Zero();
};

// A rectangle: centre, half extents along its own axes, and yaw.
struct MapRectangle {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_extents_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;

  // Corners counter-clockwise, starting at (+x, +y) of the rectangle's own frame.
  std::vector<Eigen::Vector2d> corners() const;
  // Whether a point lies inside or on the outline.
  bool contains(const Eigen::Vector2d& p_m) const;
};

class Map2D {
 public:
  void add_rectangle(const MapRectangle& rectangle) { rectangles_.push_back(rectangle); }
  const std::vector<MapRectangle>& rectangles() const { return rectangles_; }
  // A region the map does not know: not an obstacle (rays pass), not free space.
  void add_unknown(const MapRectangle& rectangle) { unknown_.push_back(rectangle); }
  const std::vector<MapRectangle>& unknown() const { return unknown_; }
  // Every edge of every outline.
  std::vector<Segment2> segments() const;
  // The bounding box of every obstacle outline; false (and lo, hi untouched) for an empty map.
  bool bounds(Eigen::Vector2d* lo_m, Eigen::Vector2d* hi_m) const;

 private:
  std::vector<MapRectangle> rectangles_;
  std::vector<MapRectangle> unknown_;  // last: a plugin built before it still reads rectangles_
};

}  // namespace driftlab
