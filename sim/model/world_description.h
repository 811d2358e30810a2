// SPDX-License-Identifier: Apache-2.0
// The static world a scenario runs in, as loaded from worlds/*.yaml: floor
// surfaces with their friction, walls and boxes. Constant during a run. A
// world may also be, or hold, an occupancy grid (a map_server map): its
// occupied cells become boxes, its unknown cells unknown regions.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "estimators/artifact.h"
#include "estimators/map2d.h"
#include "estimators/occupancy_grid.h"
#include "sim/config/config_error.h"

namespace driftlab {

struct Surface {
  std::string name;
  double friction = 0.9;  // Coulomb coefficient of the robot's tyres on this surface
};

// An axis-aligned rectangle of floor with its own surface. Later regions lie
// on top of earlier ones; the rest of the floor has the default surface.
struct FloorRegion {
  std::size_t surface_index = 0;
  std::array<double, 2> min_m{};
  std::array<double, 2> max_m{};
};

struct Wall {
  std::array<double, 2> from_m{};
  std::array<double, 2> to_m{};
  double thickness_m = 0.1;
  double height_m = 0.5;
};

struct Box {
  std::array<double, 2> center_m{};
  std::array<double, 3> size_m{};  // along the box's own x, y and z
  double yaw_rad = 0.0;
};

struct WorldDescription {
  std::string name;
  std::string source_file;
  std::vector<Surface> surfaces;
  std::size_t floor_surface_index = 0;
  std::vector<FloorRegion> floor_regions;
  std::vector<Wall> walls;  // plain walls and the walls the artifacts make, openings cut
  std::vector<Box> boxes;
  std::vector<Artifact> artifacts;  // poses in the map frame
  // Where an occupancy grid does not know what is there: no obstacle, no pose.
  std::vector<MapRectangle> unknown_regions;

  // The named artifact, or nullptr.
  const Artifact* find_artifact(const std::string& name) const;

  // The surface under a point of the floor (map frame).
  const Surface& surface_at(double x_m, double y_m) const;
  // Index of the named surface, or surfaces.size() when there is none.
  std::size_t find_surface(const std::string& name) const;
};

// Loads and validates a world file; throws ConfigError naming file, position
// and field. A map_server YAML (with `image`) is a world too: its grid's
// walls 0.5 m high on a floor of friction 0.9.
WorldDescription load_world(const std::string& path);

// Walls and unknown regions from an occupancy grid: each merged block of
// occupied cells a box `height_m` high; ConfigError (at `where`) when the
// grid's cells make more blocks than OccupancyGrid::kMostBlocks.
struct OccupancyGridWorld {
  std::vector<Box> boxes;
  std::vector<MapRectangle> unknown_regions;
};
OccupancyGridWorld grid_world(const OccupancyGrid& grid, double height_m, const SourcePosition& where);

}  // namespace driftlab
