// SPDX-License-Identifier: Apache-2.0
#include "sim/model/world_description.h"

#include <filesystem>
#include <stdexcept>

#include "sim/config/yaml_reader.h"
#include "sim/model/map_server_map.h"
#include "sim/model/world_artifacts.h"

namespace driftlab {

const Surface& WorldDescription::surface_at(double x_m, double y_m) const {
  for (auto it = floor_regions.rbegin(); it != floor_regions.rend(); ++it) {
    if (x_m >= it->min_m[0] && x_m <= it->max_m[0] && y_m >= it->min_m[1] && y_m <= it->max_m[1]) {
      return surfaces[it->surface_index];
    }
  }
  return surfaces[floor_surface_index];
}

std::size_t WorldDescription::find_surface(const std::string& name) const {
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    if (surfaces[i].name == name) return i;
  }
  return surfaces.size();
}

const Artifact* WorldDescription::find_artifact(const std::string& name) const {
  for (const Artifact& artifact : artifacts) {
    if (artifact.name == name) return &artifact;
  }
  return nullptr;
}

namespace {

// A world lies within 10 km of its origin: its maps' grids (free space, the
// filter's cone table) must stay countable, and a robot that far out is a
// typo (map coordinates in millimetres, say), not a building.
const NumberRule kWorldCoordinate{-1e4, 1e4, false};
const NumberRule kWorldSize{0.0, 2e4, true};

std::size_t surface_index(const WorldDescription& world, YamlMap& map, const std::string& key) {
  const std::string name = map.required_string(key);
  const std::size_t index = world.find_surface(name);
  if (index == world.surfaces.size()) {
    map.fail(key, "names surface '" + name + "', which the world's surfaces do not define");
  }
  return index;
}
const NumberRule kWallHeight{0.0, 100.0, true};

// A map_server map alone: one floor, the grid's walls.
WorldDescription world_of_map_server_map(const std::string& path) {
  WorldDescription world;
  world.source_file = path;
  world.name = std::filesystem::path(path).stem().string();
  world.surfaces.push_back({"floor", 0.9});
  const OccupancyGridWorld walls = grid_world(load_map_server_map(path), 0.5, {path, 0, 0});
  world.boxes = walls.boxes;
  world.unknown_regions = walls.unknown_regions;
  return world;
}

}  // namespace

OccupancyGridWorld grid_world(const OccupancyGrid& grid, double height_m, const SourcePosition& where) {
  OccupancyGridWorld out;
  try {
    for (const GridBlock& block : grid.blocks(CellState::kOccupied)) {
      const MapRectangle r = grid.rectangle(block);
      Box box;
      box.center_m = {r.center_m.x(), r.center_m.y()};
      box.size_m = {2.0 * r.half_extents_m.x(), 2.0 * r.half_extents_m.y(), height_m};
      box.yaw_rad = r.yaw_rad;
      out.boxes.push_back(box);
    }
    for (const GridBlock& block : grid.blocks(CellState::kUnknown)) out.unknown_regions.push_back(grid.rectangle(block));
  } catch (const std::length_error& e) {
    throw ConfigError(where, e.what());
  }
  if (out.boxes.empty()) throw ConfigError(where, "the occupancy grid has no occupied cell: no wall to drive between");
  return out;
}

// Long: a world file's blocks in file order (surfaces first: the floor,
// walls and boxes name them), each checked as it is read.
WorldDescription load_world(const std::string& path) {
  const YAML::Node document = load_yaml_file(path);
  if (is_map_server_yaml(document)) return world_of_map_server_map(path);
  WorldDescription world;
  world.source_file = path;
  YamlMap root(document, path, "");
  world.name = root.string("name", "world");

  YamlMap surfaces = root.map("surfaces");
  for (const std::string& name : surfaces.keys()) {
    YamlMap entry = surfaces.map(name);
    world.surfaces.push_back({name, entry.required_number("friction", kNonNegative)});
    entry.finish();
  }
  if (world.surfaces.empty()) root.fail("surfaces", "must define at least one surface");

  YamlMap floor = root.map("floor");
  world.floor_surface_index = surface_index(world, floor, "surface");
  const auto regions = floor.sequence("regions");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    YamlMap entry(regions[i], path, "floor.regions[" + std::to_string(i) + "]");
    FloorRegion region;
    region.surface_index = surface_index(world, entry, "surface");
    region.min_m = entry.required_vec2("min", kWorldCoordinate);
    region.max_m = entry.required_vec2("max", kWorldCoordinate);
    if (!(region.max_m[0] > region.min_m[0] && region.max_m[1] > region.min_m[1])) {
      entry.fail("max", "must exceed min in both x and y");
    }
    entry.finish();
    world.floor_regions.push_back(region);
  }
  floor.finish();

  const auto walls = root.sequence("walls");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    YamlMap entry(walls[i], path, "walls[" + std::to_string(i) + "]");
    Wall wall;
    wall.from_m = entry.required_vec2("from", kWorldCoordinate);
    wall.to_m = entry.required_vec2("to", kWorldCoordinate);
    wall.thickness_m = entry.number("thickness", wall.thickness_m, kWorldSize);
    wall.height_m = entry.number("height", wall.height_m, kWorldSize);
    if (wall.from_m == wall.to_m) entry.fail("to", "must differ from 'from' (a wall needs a length > 0)");
    entry.finish();
    world.walls.push_back(wall);
  }

  const auto boxes = root.sequence("boxes");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    YamlMap entry(boxes[i], path, "boxes[" + std::to_string(i) + "]");
    Box box;
    box.center_m = entry.required_vec2("center", kWorldCoordinate);
    box.size_m = entry.required_vec3("size", kWorldSize);
    box.yaw_rad = entry.number("yaw", 0.0);
    entry.finish();
    world.boxes.push_back(box);
  }
  ArtifactWallStyle style;
  if (root.has("artifact_walls")) {
    YamlMap walls_style = root.map("artifact_walls");
    style.thickness_m = walls_style.number("thickness", style.thickness_m, kWorldSize);
    style.height_m = walls_style.number("height", style.height_m, kWorldSize);
    walls_style.finish();
  }
  const auto artifacts = root.sequence("artifacts");
  for (std::size_t i = 0; i < artifacts.size(); ++i) {
    YamlMap entry(artifacts[i], path, "artifacts[" + std::to_string(i) + "]");
    Artifact artifact;
    artifact.name = entry.required_string("name");
    if (world.find_artifact(artifact.name)) entry.fail("name", "'" + artifact.name + "' names an earlier artifact too");
    const std::string kind = entry.required_string("kind");
    artifact.kind = required_choice<ArtifactKind>(entry, "kind",
                                    {{"point", ArtifactKind::kPoint}, {"wall", ArtifactKind::kWall},
                                     {"corridor", ArtifactKind::kCorridor}, {"lane", ArtifactKind::kLane},
                                     {"door", ArtifactKind::kDoor}, {"junction", ArtifactKind::kJunction}});
    const auto pose = entry.required_vec3("pose", kWorldCoordinate);
    artifact.pose = {pose[0], pose[1], wrap_angle(pose[2])};
    artifact.width_m = entry.number("width", 0.0, kWorldSize);
    artifact.length_m = entry.number("length", 0.0, kWorldSize);
    const std::string problem = artifact.validate();
    if (!problem.empty()) entry.fail("kind", "(" + kind + "): " + problem);
    entry.finish();
    world.artifacts.push_back(artifact);
  }
  world.walls = walls_with_artifacts(world.walls, world.artifacts, style);
  // A building that exists as a SLAM map, with this file's surfaces, walls and artifacts added.
  if (root.has("grid")) {
    YamlMap grid = root.map("grid");
    const std::string file = grid.required_string("map");
    const std::string grid_path = (std::filesystem::path(path).parent_path() / file).lexically_normal().string();
    const double height_m = grid.number("wall_height", 0.5, kWallHeight);
    const SourcePosition where = position_of(grid.value("map"), path);
    grid.finish();
    const OccupancyGridWorld walls = grid_world(load_map_server_map(grid_path), height_m, where);
    world.boxes.insert(world.boxes.end(), walls.boxes.begin(), walls.boxes.end());
    world.unknown_regions = walls.unknown_regions;
  }
  root.finish();
  return world;
}

}  // namespace driftlab
