// SPDX-License-Identifier: Apache-2.0
#include "sim/model/png_codec.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace driftlab {

namespace {

void append(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
void flush(png_structp) {}

struct Source {
  const std::string* bytes;
  std::size_t at = 0;
};
void take(png_structp png, png_bytep data, png_size_t length) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (length > source->bytes->size() - source->at) png_error(png, "the file ends inside the image");
  std::memcpy(data, source->bytes->data() + source->at, length);
  source->at += length;
}
// libpng's messages end up in the exception; nothing is printed.
void keep_error(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}
void ignore_warning(png_structp, png_const_charp) {}

int color_type_of(int channels) {
  switch (channels) {
    case 1: return PNG_COLOR_TYPE_GRAY;
    case 2: return PNG_COLOR_TYPE_GRAY_ALPHA;
    case 3: return PNG_COLOR_TYPE_RGB;
    case 4: return PNG_COLOR_TYPE_RGBA;
    default: throw std::runtime_error("png: an image has 1 to 4 channels, got " + std::to_string(channels));
  }
}

}  // namespace

bool png_written_by_driftlab(const std::string& head) {
  static const std::string kSignature = "\x89PNG\r\n\x1a\n", kSoftware("Software\0driftlab", 17);
  if (head.compare(0, kSignature.size(), kSignature) != 0) return false;
  // Chunks: a 4-byte big-endian length, a 4-byte type, the data, a CRC.
  for (std::size_t at = kSignature.size(); at + 8 <= head.size();) {
    std::uint32_t length = 0;
    for (int i = 0; i < 4; ++i) length = length << 8 | static_cast<unsigned char>(head[at + static_cast<std::size_t>(i)]);
    const std::string type = head.substr(at + 4, 4);
    if (type == "IDAT" || type == "IEND") return false;  // libpng writes text before the image
    if (type == "tEXt" && length == kSoftware.size() && head.compare(at + 8, kSoftware.size(), kSoftware) == 0) return true;
    if (length > head.size()) return false;
    at += 12 + static_cast<std::size_t>(length);
  }
  return false;
}

std::string encode_png(int width, int height, int channels, const std::uint8_t* pixels) {
  const int color_type = color_type_of(channels);
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: cannot create a writer");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  png_set_write_fn(png, &out, append, flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  char key[] = "Software", text[] = "driftlab";
  png_text software{};
  software.compression = PNG_TEXT_COMPRESSION_NONE;
  software.key = key;
  software.text = text;
  png_set_text(png, info, &software, 1);
  png_write_info(png, info);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(pixels + static_cast<std::size_t>(y) * row_bytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

PixelImage decode_png(const std::string& bytes, std::size_t most_pixels) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw std::runtime_error("not a PNG file (its first bytes are not PNG's signature)");
  }
  std::string message;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, keep_error, ignore_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng: cannot create a reader");
  }
  Source source{&bytes};
  PixelImage image;
  std::vector<png_bytep> rows;
  // Locals that a longjmp may skip past stay outside; everything libpng
  // allocates is freed by png_destroy_read_struct.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("a broken PNG file: " + message);
  }
  png_set_read_fn(png, &source, take);
  png_set_user_limits(png, 1u << 20, 1u << 20);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  if (static_cast<double>(width) * static_cast<double>(height) > static_cast<double>(most_pixels)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("a PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                             " pixels; at most " + std::to_string(most_pixels));
  }
  png_set_expand(png);      // palette to RGB, grey below 8 bits to 8, tRNS to alpha
  png_set_strip_16(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.channels = png_get_channels(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  if (row_bytes != static_cast<std::size_t>(width) * static_cast<std::size_t>(image.channels)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng: unexpected row size");
  }
  image.pixels.resize(row_bytes * height);
  rows.resize(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = image.pixels.data() + static_cast<std::size_t>(y) * row_bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace driftlab
