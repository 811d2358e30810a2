// SPDX-License-Identifier: Apache-2.0
// PNG encoding and decoding with libpng: snapshots are written with it,
// occupancy-grid images read and written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace driftlab {

// An 8-bit image, rows top to bottom: 1 channel (grey), 2 (grey, alpha),
// 3 (RGB) or 4 (RGBA) a pixel.
struct PixelImage {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;  // width·height·channels
};

// The PNG file's bytes, with a tEXt chunk "Software: driftlab" before the
// image data; throws std::runtime_error if libpng fails.
std::string encode_png(int width, int height, int channels, const std::uint8_t* pixels);

// Whether the start of a PNG file (its first 64 KB will do) holds that
// chunk: driftlab replaces a PNG of its own, not one that merely is a PNG.
// Its plots (tools/plot_run.py) carry the same.
bool png_written_by_driftlab(const std::string& head);

// A PNG file's image, any colour type and depth brought to 8 bits (a
// palette expanded to RGB(A), 16 bits cut to their high byte). Images of
// more than `most_pixels` pixels are refused before they are decoded.
// Throws std::runtime_error naming what is wrong.
PixelImage decode_png(const std::string& bytes, std::size_t most_pixels);

}  // namespace driftlab
