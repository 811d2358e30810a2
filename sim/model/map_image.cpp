// SPDX-License-Identifier: Apache-2.0
#include "sim/model/map_image.h"

#include <cctype>
#include <fstream>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

namespace {

// Netpbm (PGM, PPM): "P5 <width> <height> <maxval>" with comments, then
// one whitespace and the samples (1 or 2 bytes each, big-endian), or the
// samples as decimal numbers for P2 and P3.
class PnmReader {
 public:
  PnmReader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  PixelImage read() {
    const char kind = bytes_[1];
    const bool plain = kind == '2' || kind == '3';
    const int channels = kind == '2' || kind == '5' ? 1 : 3;
    at_ = 2;
    const long long width = header_number("width"), height = header_number("height");
    const long long maxval = header_number("maxval");
    if (width < 1 || height < 1) fail("the header gives " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
    if (maxval < 1 || maxval > 65535) fail("the header's maxval is " + std::to_string(maxval) + "; it must be 1 to 65535");
    if (static_cast<double>(width) * static_cast<double>(height) > static_cast<double>(kMostMapPixels)) {
      fail("an image of " + std::to_string(width) + " x " + std::to_string(height) + " pixels; at most 1e8");
    }
    PixelImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    image.channels = channels;
    const std::size_t samples = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels;
    image.pixels.resize(samples);
    const auto scaled = [&](long long v) {
      if (v > maxval) fail("a sample of " + std::to_string(v) + " exceeds the header's maxval " + std::to_string(maxval));
      return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
    };
    if (plain) {
      for (std::size_t i = 0; i < samples; ++i) {
        skip_space();
        if (at_ >= bytes_.size()) fail(pixel_count_problem(i, samples));
        image.pixels[i] = scaled(number("a sample"));
      }
      return image;
    }
    if (at_ >= bytes_.size() || !std::isspace(static_cast<unsigned char>(bytes_[at_]))) fail("no whitespace after the header");
    ++at_;
    const std::size_t width_bytes = maxval > 255 ? 2 : 1;
    const std::size_t have = bytes_.size() - at_;
    if (have != samples * width_bytes) {
      fail("the header gives " + std::to_string(width) + " x " + std::to_string(height) + " pixels (" +
           std::to_string(samples * width_bytes) + " bytes of samples), the file holds " + std::to_string(have));
    }
    for (std::size_t i = 0; i < samples; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(bytes_.data() + at_ + i * width_bytes);
      image.pixels[i] = scaled(width_bytes == 2 ? (p[0] << 8 | p[1]) : p[0]);
    }
    return image;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw ConfigError({path_, 0, 0}, "PNM image: " + message); }

  std::string pixel_count_problem(std::size_t read, std::size_t wanted) const {
    return "the header promises " + std::to_string(wanted) + " samples, the file holds " + std::to_string(read);
  }

  void skip_space() {
    while (at_ < bytes_.size()) {
      const char c = bytes_[at_];
      if (c == '#') {
        while (at_ < bytes_.size() && bytes_[at_] != '\n' && bytes_[at_] != '\r') ++at_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else {
        return;
      }
    }
  }

  long long number(const std::string& what) {
    long long value = 0;
    std::size_t digits = 0;
    while (at_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[at_]))) {
      if (value > 1'000'000'000) fail(what + " has too many digits");
      value = value * 10 + (bytes_[at_++] - '0');
      ++digits;
    }
    if (digits == 0) fail("expected " + what + " as a decimal number");
    return value;
  }

  long long header_number(const std::string& what) {
    skip_space();
    return number("the header's " + what);
  }

  const std::string& bytes_;
  const std::string& path_;
  std::size_t at_ = 0;
};

}  // namespace

PixelImage decode_map_image(const std::string& bytes, const std::string& path) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '3' || bytes[1] == '5' || bytes[1] == '6')) {
    return PnmReader(bytes, path).read();
  }
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    try {
      return decode_png(bytes, kMostMapPixels);
    } catch (const std::runtime_error& e) {
      throw ConfigError({path, 0, 0}, std::string("PNG image: ") + e.what());
    }
  }
  throw ConfigError({path, 0, 0}, "is not a map image: driftlab reads PGM and PPM (P2, P3, P5, P6) and PNG");
}

PixelImage read_map_image(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open the map image");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<std::size_t>(size) > kMostMapImageBytes) {
    throw ConfigError({path, 0, 0}, "a map image of " + std::to_string(size) + " bytes; at most 256 MB");
  }
  in.seekg(0);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (in.gcount() != size) throw ConfigError({path, 0, 0}, "the map image could not be read whole");
  return decode_map_image(bytes, path);
}

std::string encode_pgm(const PixelImage& grey) {
  if (grey.channels != 1) throw std::invalid_argument("encode_pgm: a grey image has 1 channel");
  std::string out = kDriftlabPgmSignature + std::to_string(grey.width) + " " + std::to_string(grey.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(grey.pixels.data()), grey.pixels.size());
  return out;
}

}  // namespace driftlab
