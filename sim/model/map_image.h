// SPDX-License-Identifier: Apache-2.0
// The image of a map_server map: PGM or PPM (binary P5/P6 or plain P2/P3)
// or PNG, read into 8-bit pixels, rows top to bottom; and a grey image
// written as binary PGM.
#pragma once

#include <cstddef>
#include <string>

#include "sim/model/png_codec.h"

namespace driftlab {

// At most as many pixels as an occupancy grid has cells, and a file of at
// most 256 MB.
inline constexpr std::size_t kMostMapPixels = 100'000'000;
inline constexpr std::size_t kMostMapImageBytes = 256u << 20;

// Reads a map image, told apart by its first bytes (not its name). A
// missing file, a special file, an unknown format, a header that does not
// match the pixels that follow, or an image over the bounds is one
// ConfigError naming the file.
PixelImage read_map_image(const std::string& path);
// The same, from the file's bytes (tests and fuzz targets decode images in
// memory); `path` names the file in errors.
PixelImage decode_map_image(const std::string& bytes, const std::string& path);

// A grey image (1 channel) as a binary PGM file's bytes.
std::string encode_pgm(const PixelImage& grey);
// How each PGM encode_pgm writes begins (a comment names driftlab): one
// that begins so is driftlab's to replace.
inline const std::string kDriftlabPgmSignature = "P5\n# driftlab\n";

}  // namespace driftlab
