// SPDX-License-Identifier: Apache-2.0
// ROS's map_server maps: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh, mode) beside a PGM or PNG image, read into
// an occupancy grid the way map_server and AMCL read them, and written back
// the way map_saver writes them.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "estimators/occupancy_grid.h"
#include "sim/model/png_codec.h"

namespace driftlab {

enum class MapServerMode { kTrinary, kScale, kRaw };

struct MapServerSettings {
  std::string image;        // as the YAML names it
  std::string image_path;   // resolved against the YAML's folder
  double resolution_m = 0.05;
  Pose2 origin;             // of the image's lower-left pixel, in the map frame
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapServerMode mode = MapServerMode::kTrinary;
};

// Whether a YAML document is a map_server map's (it has `image`).
bool is_map_server_yaml(const YAML::Node& root);

// A map_server YAML's settings; ConfigError naming the file, position and
// field: a resolution ≤ 0 or over 10 m, thresholds outside [0, 1] or with
// free_thresh ≥ occupied_thresh, an origin beyond 10 km, an unknown mode or key.
MapServerSettings read_map_server_settings(const YAML::Node& root, const std::string& yaml_path);

// One pixel's cell, as map_server then AMCL see it. Trinary and scale: the
// channels' mean v (negated when asked), occupancy p = (255 − v)/255,
// occupied above occupied_thresh, free below free_thresh, unknown between
// (scale's in-between values are neither 0 nor 100, which AMCL reads as
// unknown; so is a pixel that is not fully opaque in scale mode). Raw: the
// mean is the value itself: 0 free, 100 occupied, anything else unknown.
CellState map_server_cell(const MapServerSettings& settings, const std::uint8_t* pixel, int channels);

// The grid of a map image (rows top to bottom) under these settings.
OccupancyGrid map_server_grid(const MapServerSettings& settings, const PixelImage& image);

// Reads the YAML and its image; every problem is one ConfigError.
OccupancyGrid load_map_server_map(const std::string& yaml_path);

// A grid as map_saver writes it: occupied 0, free 254, unknown 205, trinary
// with its default thresholds, so load_map_server_map reads the same cells back.
struct MapServerFiles {
  std::string yaml;   // begins with kMapServerYamlSignature
  std::string image;  // PNG or PGM bytes
};
inline const std::string kMapServerYamlSignature = "# driftlab map: ";
MapServerFiles encode_map_server_map(const OccupancyGrid& grid, const std::string& image_name, bool png);

}  // namespace driftlab
