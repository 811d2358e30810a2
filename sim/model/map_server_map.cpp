// SPDX-License-Identifier: Apache-2.0
#include "sim/model/map_server_map.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "sim/config/yaml_reader.h"
#include "sim/model/map_image.h"

namespace driftlab {

namespace {

// The shortest text that reads back to the same double.
std::string shortest(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool is_map_server_yaml(const YAML::Node& root) { return root.IsMap() && root["image"]; }

MapServerSettings read_map_server_settings(const YAML::Node& root, const std::string& yaml_path) {
  YamlMap map(root, yaml_path, "");
  MapServerSettings s;
  s.image = map.required_string("image");
  if (s.image.empty()) map.fail("image", "must name the map's image file");
  s.image_path = (std::filesystem::path(yaml_path).parent_path() / s.image).lexically_normal().string();
  s.resolution_m = map.required_number("resolution", {0.0, 10.0, true});
  const auto origin = map.required_vec3("origin", {-1e4, 1e4, false});
  s.origin = {origin[0], origin[1], wrap_angle(origin[2])};
  // map_saver writes negate as 0 or 1; YAML's true/false mean the same.
  if (map.has("negate")) {
    const YAML::Node value = map.value("negate");
    const std::string text = value.IsScalar() ? value.Scalar() : "";
    if (text == "0" || text == "false") {
      s.negate = false;
    } else if (text == "1" || text == "true") {
      s.negate = true;
    } else {
      map.fail("negate", "must be 0 or 1, got '" + text + "'");
    }
  }
  const NumberRule unit{0.0, 1.0, false};
  s.occupied_thresh = map.number("occupied_thresh", s.occupied_thresh, unit);
  s.free_thresh = map.number("free_thresh", s.free_thresh, unit);
  if (!(s.free_thresh < s.occupied_thresh)) {
    map.fail("free_thresh", "must be below occupied_thresh (" + std::to_string(s.occupied_thresh) + "), got " +
                                std::to_string(s.free_thresh));
  }
  s.mode = choice(map, "mode", MapServerMode::kTrinary,
                  {{"trinary", MapServerMode::kTrinary}, {"scale", MapServerMode::kScale}, {"raw", MapServerMode::kRaw}});
  map.finish();
  return s;
}

CellState map_server_cell(const MapServerSettings& s, const std::uint8_t* pixel, int channels) {
  const bool alpha = channels == 2 || channels == 4;
  const int colours = alpha ? channels - 1 : channels;
  int sum = 0;
  for (int k = 0; k < colours; ++k) sum += pixel[k];
  const double mean = static_cast<double>(sum) / colours;
  if (s.mode == MapServerMode::kRaw) {
    // map_server truncates the mean to its byte.
    const int value = sum / colours;
    return value == 0 ? CellState::kFree : value == 100 ? CellState::kOccupied : CellState::kUnknown;
  }
  if (s.mode == MapServerMode::kScale && alpha && pixel[channels - 1] < 255) return CellState::kUnknown;
  const double v = s.negate ? 255.0 - mean : mean;
  const double occupancy = (255.0 - v) / 255.0;
  if (occupancy > s.occupied_thresh) return CellState::kOccupied;
  if (occupancy < s.free_thresh) return CellState::kFree;
  return CellState::kUnknown;
}

OccupancyGrid map_server_grid(const MapServerSettings& s, const PixelImage& image) {
  std::vector<CellState> cells(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  const auto channels = static_cast<std::size_t>(image.channels);
  for (int row = 0; row < image.height; ++row) {
    const int image_row = image.height - 1 - row;  // the image's top row is the grid's last
    for (int column = 0; column < image.width; ++column) {
      const std::size_t pixel = (static_cast<std::size_t>(image_row) * image.width + column) * channels;
      cells[static_cast<std::size_t>(row) * image.width + column] =
          map_server_cell(s, &image.pixels[pixel], image.channels);
    }
  }
  return OccupancyGrid(image.width, image.height, s.resolution_m, s.origin, std::move(cells));
}

OccupancyGrid load_map_server_map(const std::string& yaml_path) {
  const YAML::Node root = load_yaml_file(yaml_path);
  const MapServerSettings settings = read_map_server_settings(root, yaml_path);
  // A missing image is the YAML's mistake (its `image` field); a broken one is the image's.
  try {
    check_input_file(settings.image_path);
  } catch (const ConfigError& e) {
    throw ConfigError(position_of(root["image"], yaml_path), "image '" + settings.image + "' (" + settings.image_path + "): " + e.message());
  }
  const PixelImage image = read_map_image(settings.image_path);
  // Every corner of the grid stays within the worlds' 10 km.
  const double extent_m = std::hypot(image.width, image.height) * settings.resolution_m;
  if (std::hypot(settings.origin.x_m, settings.origin.y_m) + extent_m > 2e4) {
    throw ConfigError(position_of(root["resolution"], yaml_path),
                      "resolution: the image spans " + std::to_string(extent_m) + " m at this resolution; a map lies within 10 km of its origin");
  }
  return map_server_grid(settings, image);
}

MapServerFiles encode_map_server_map(const OccupancyGrid& grid, const std::string& image_name, bool png) {
  PixelImage grey;
  grey.width = grid.columns();
  grey.height = grid.rows();
  grey.channels = 1;
  grey.pixels.resize(static_cast<std::size_t>(grey.width) * static_cast<std::size_t>(grey.height));
  for (int row = 0; row < grid.rows(); ++row) {
    for (int column = 0; column < grid.columns(); ++column) {
      const CellState state = grid.at(column, row);
      grey.pixels[static_cast<std::size_t>(grid.rows() - 1 - row) * grey.width + column] =
          state == CellState::kOccupied ? 0 : state == CellState::kFree ? 254 : 205;
    }
  }
  MapServerFiles files;
  files.image = png ? encode_png(grey.width, grey.height, 1, grey.pixels.data()) : encode_pgm(grey);
  const Pose2& origin = grid.origin();
  files.yaml = kMapServerYamlSignature + std::to_string(grid.columns()) + " x " + std::to_string(grid.rows()) +
               " cells (occupied 0, free 254, unknown 205)\nimage: " + quoted(image_name) +
               "\nresolution: " + shortest(grid.resolution_m()) + "\norigin: [" + shortest(origin.x_m) + ", " +
               shortest(origin.y_m) + ", " + shortest(origin.theta_rad) +
               "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  return files;
}

}  // namespace driftlab
