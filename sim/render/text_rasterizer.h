// SPDX-License-Identifier: Apache-2.0
// Text drawn with FreeType into an RgbaImage (anti-aliased, blended).
// Owns its FreeType library and face; not copyable.
#pragma once

#include <string>

#include "sim/render/rgba_image.h"

struct FT_LibraryRec_;
struct FT_FaceRec_;

namespace driftlab {

// DejaVu Sans from Debian's fonts-dejavu-core.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class TextRasterizer {
 public:
  // Throws std::runtime_error naming the font file if it cannot be loaded.
  explicit TextRasterizer(const std::string& font_path = kDefaultFontPath, int pixel_height = 14);
  ~TextRasterizer();
  TextRasterizer(const TextRasterizer&) = delete;
  TextRasterizer& operator=(const TextRasterizer&) = delete;

  // Draws UTF-8 text with its baseline at y, starting at x; returns the advance in pixels.
  int draw(RgbaImage& image, int x, int y_baseline, const std::string& text, Rgba color);
  int width(const std::string& text);

 private:
  int layout(RgbaImage* image, int x, int y_baseline, const std::string& text, Rgba color);

  FT_LibraryRec_* library_ = nullptr;
  FT_FaceRec_* face_ = nullptr;
};

}  // namespace driftlab
