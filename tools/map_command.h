// SPDX-License-Identifier: Apache-2.0
// driftlab map: a world's map written as a map_server map (YAML and image),
// so a world drawn in driftlab's YAML and an occupancy grid round-trip.
#pragma once

#include <string>

namespace driftlab {

// Writes `out_yaml` and its image beside it (the YAML's name with .png or
// .pgm) from the world file `world_path` (driftlab's YAML or a map_server
// map), rasterized at `resolution_m`. Returns the exit code; bad input
// throws ConfigError, files it may not replace std::runtime_error.
int map_command(const std::string& world_path, const std::string& out_yaml, double resolution_m,
                const std::string& image_format);

}  // namespace driftlab
