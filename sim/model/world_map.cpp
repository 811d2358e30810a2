// SPDX-License-Identifier: Apache-2.0
#include "sim/model/world_map.h"

#include <cmath>

namespace driftlab {

MapRectangle wall_rectangle(const Wall& wall) {
  const double dx = wall.to_m[0] - wall.from_m[0], dy = wall.to_m[1] - wall.from_m[1];
  MapRectangle r;
  r.center_m = {wall.from_m[0] + 0.5 * dx, wall.from_m[1] + 0.5 * dy};
  r.half_extents_m = {0.5 * std::hypot(dx, dy), 0.5 * wall.thickness_m};
  r.yaw_rad = std::atan2(dy, dx);
  return r;
}

MapRectangle box_rectangle(const Box& box) {
  MapRectangle r;
  r.center_m = {box.center_m[0], box.center_m[1]};
  r.half_extents_m = {0.5 * box.size_m[0], 0.5 * box.size_m[1]};
  r.yaw_rad = box.yaw_rad;
  return r;
}

Map2D build_map(const WorldDescription& world) {
  Map2D map;
  for (const Wall& wall : world.walls) map.add_rectangle(wall_rectangle(wall));
  for (const Box& box : world.boxes) map.add_rectangle(box_rectangle(box));
  for (const MapRectangle& region : world.unknown_regions) map.add_unknown(region);
  return map;
}

}  // namespace driftlab
