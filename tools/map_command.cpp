// SPDX-License-Identifier: Apache-2.0
#include "tools/map_command.h"

#include <cstdio>
#include <filesystem>

#include "estimators/occupancy_grid.h"
#include "sim/config/config_error.h"
#include "sim/config/shipped_data.h"
#include "sim/model/map_image.h"
#include "sim/model/map_server_map.h"
#include "sim/model/world_description.h"
#include "sim/model/world_map.h"
#include "tools/output_file.h"

namespace driftlab {

namespace {
std::string metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}
}  // namespace

int map_command(const std::string& world_argument, const std::string& out_yaml, double resolution_m,
                const std::string& image_format) {
  if (!(resolution_m >= 0.001 && resolution_m <= 10.0)) {
    throw ConfigError({"--resolution", 0, 0}, "must lie in [0.001, 10] m, got " + metres(resolution_m));
  }
  const std::filesystem::path yaml_path(out_yaml);
  if (yaml_path.extension() != ".yaml") throw ConfigError({out_yaml, 0, 0}, "--out must name a .yaml file");
  const bool png = image_format == "png";
  const std::filesystem::path image_path = std::filesystem::path(yaml_path).replace_extension(png ? ".png" : ".pgm");
  const std::string image_signature = png ? kPngSignature : kDriftlabPgmSignature;
  check_output_file(out_yaml, kMapServerYamlSignature);
  check_output_file(image_path.string(), image_signature);

  const std::string world_path = argument_file(DataKind::kWorld, world_argument);  // a file, or `office`
  const WorldDescription world = load_world(world_path);
  OccupancyGrid grid;
  try {
    grid = OccupancyGrid::from_map(build_map(world), resolution_m);
  } catch (const std::invalid_argument& e) {
    throw ConfigError({world_path, 0, 0}, e.what());
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const CellState state : grid.cells()) ++counts[static_cast<int>(state)];
  if (counts[static_cast<int>(CellState::kFree)] == 0) {
    throw ConfigError({world_path, 0, 0}, "at " + metres(resolution_m) +
                                              " m no cell is enclosed by the walls (are they thinner than a cell?)");
  }
  const MapServerFiles files = encode_map_server_map(grid, image_path.filename().string(), png);
  // The folder it goes into, as `run` makes runs/ (a file in the way is the write's error below).
  std::error_code ignored;
  if (yaml_path.has_parent_path()) std::filesystem::create_directories(yaml_path.parent_path(), ignored);
  // The image first: a YAML on disk always has its image.
  write_output_file(image_path.string(), files.image, image_signature);
  write_output_file(out_yaml, files.yaml, kMapServerYamlSignature);
  std::printf("%s: %s at %g m, %d x %d cells (%zu occupied, %zu free, %zu unknown); image %s\n", out_yaml.c_str(),
                world.name.c_str(), resolution_m, grid.columns(), grid.rows(), counts[static_cast<int>(CellState::kOccupied)],
               counts[static_cast<int>(CellState::kFree)], counts[static_cast<int>(CellState::kUnknown)],
               image_path.filename().string().c_str());
  return 0;
}

}  // namespace driftlab
