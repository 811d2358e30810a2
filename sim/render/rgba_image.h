// SPDX-License-Identifier: Apache-2.0
// An 8-bit RGBA image, rows top to bottom.
#pragma once

#include <cstdint>
#include <vector>

namespace driftlab {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width·height·4, row 0 at the top

  RgbaImage() = default;
  RgbaImage(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 4, 0) {}
  Rgba at(int x, int y) const {
    const std::uint8_t* p = &pixels[(static_cast<std::size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  // Blends `color` over the pixel with coverage 0..255.
  void blend(int x, int y, Rgba color, int coverage) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::uint8_t* p = &pixels[(static_cast<std::size_t>(y) * width + x) * 4];
    const int alpha = coverage * color.a / 255;
    p[0] = static_cast<std::uint8_t>((color.r * alpha + p[0] * (255 - alpha)) / 255);
    p[1] = static_cast<std::uint8_t>((color.g * alpha + p[1] * (255 - alpha)) / 255);
    p[2] = static_cast<std::uint8_t>((color.b * alpha + p[2] * (255 - alpha)) / 255);
  }
};

}  // namespace driftlab
