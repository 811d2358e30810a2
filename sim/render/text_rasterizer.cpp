// SPDX-License-Identifier: Apache-2.0
#include "sim/render/text_rasterizer.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdexcept>

namespace driftlab {

TextRasterizer::TextRasterizer(const std::string& font_path, int pixel_height) {
  if (FT_Init_FreeType(&library_)) throw std::runtime_error("FreeType: cannot initialize");
  if (FT_New_Face(library_, font_path.c_str(), 0, &face_)) {
    FT_Done_FreeType(library_);
    throw std::runtime_error(font_path + ": cannot load the font (install fonts-dejavu-core)");
  }
  FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(pixel_height));
}

TextRasterizer::~TextRasterizer() {
  FT_Done_Face(face_);
  FT_Done_FreeType(library_);
}

namespace {
// Next code point of UTF-8 text (invalid bytes read as themselves).
char32_t next_code_point(const std::string& text, std::size_t* i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(*i);
  int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
  if (*i + extra >= text.size() + (extra ? 0 : 1)) extra = 0;
  char32_t code = extra == 0 ? c : extra == 1 ? c & 0x1F : extra == 2 ? c & 0x0F : c & 0x07;
  for (int k = 1; k <= extra; ++k) code = (code << 6) | (byte(*i + k) & 0x3F);
  *i += 1 + extra;
  return code;
}
}  // namespace

int TextRasterizer::layout(RgbaImage* image, int x, int y_baseline, const std::string& text, Rgba color) {
  int pen = x;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t code = next_code_point(text, &i);
    if (FT_Load_Char(face_, code, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot glyph = face_->glyph;
    if (image) {
      const FT_Bitmap& bitmap = glyph->bitmap;
      for (unsigned row = 0; row < bitmap.rows; ++row) {
        for (unsigned col = 0; col < bitmap.width; ++col) {
          const int coverage = bitmap.buffer[row * bitmap.pitch + col];
          if (coverage) image->blend(pen + glyph->bitmap_left + col, y_baseline - glyph->bitmap_top + row, color, coverage);
        }
      }
    }
    pen += static_cast<int>(glyph->advance.x >> 6);
  }
  return pen - x;
}

int TextRasterizer::draw(RgbaImage& image, int x, int y_baseline, const std::string& text, Rgba color) {
  return layout(&image, x, y_baseline, text, color);
}

int TextRasterizer::width(const std::string& text) { return layout(nullptr, 0, 0, text, {}); }

}  // namespace driftlab
