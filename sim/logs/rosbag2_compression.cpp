// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/rosbag2_compression.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <zstd.h>

#include "sim/config/config_error.h"
#include "sim/logs/bag_message_decode.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

void decompress_file(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  if (!in || !out) throw ConfigError({from, 0, 0}, "cannot be decompressed (cannot open it, or the temporary copy)");
  std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> stream(ZSTD_createDStream(), ZSTD_freeDStream);
  std::vector<char> input(ZSTD_DStreamInSize()), output(ZSTD_DStreamOutSize());
  std::uint64_t written = 0;
  std::size_t last = 1;  // 0 once a frame ends exactly
  while (in) {
    in.read(input.data(), static_cast<std::streamsize>(input.size()));
    ZSTD_inBuffer chunk{input.data(), static_cast<std::size_t>(in.gcount()), 0};
    while (chunk.pos < chunk.size) {
      ZSTD_outBuffer room{output.data(), output.size(), 0};
      last = ZSTD_decompressStream(stream.get(), &room, &chunk);
      if (ZSTD_isError(last)) throw ConfigError({from, 0, 0}, std::string("does not decompress as zstd: ") + ZSTD_getErrorName(last));
      written += room.pos;
      if (written > kMostDecompressedBagBytes) throw ConfigError({from, 0, 0}, "decompresses to over 16 GiB, more than driftlab reads");
      out.write(output.data(), static_cast<std::streamsize>(room.pos));
    }
  }
  if (last != 0) throw ConfigError({from, 0, 0}, "ends inside a zstd frame: truncated");
  out.close();
  if (!out) throw ConfigError({from, 0, 0}, "cannot be decompressed: its temporary copy cannot be written");
}

}  // namespace

DecompressedBagFiles::DecompressedBagFiles(const std::vector<std::string>& compressed) {
  std::string pattern = (fs::temp_directory_path() / "driftlab-bag-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder for a compressed bag");
  folder_ = pattern;
  try {
    for (std::size_t i = 0; i < compressed.size(); ++i) {
      // NAME_0.db3.zstd -> NAME_0.db3, numbered so that two files never share a name.
      std::string name = fs::path(compressed[i]).filename().string();
      if (fs::path(name).extension() == ".zstd") name = fs::path(name).stem().string();
      const std::string path = (fs::path(folder_) / (std::to_string(i) + "_" + name)).string();
      decompress_file(compressed[i], path);
      paths_.push_back(path);
    }
  } catch (...) {
    std::error_code error;
    fs::remove_all(folder_, error);
    throw;
  }
}

DecompressedBagFiles::~DecompressedBagFiles() {
  std::error_code error;
  fs::remove_all(folder_, error);
}

std::vector<std::uint8_t> zstd_message(const void* data, std::size_t size) {
  const unsigned long long n = ZSTD_getFrameContentSize(data, size);
  if (n == ZSTD_CONTENTSIZE_ERROR) throw std::runtime_error("is not a zstd frame (the bag says its messages are compressed)");
  if (n == ZSTD_CONTENTSIZE_UNKNOWN || n > kMostBagMessageBytes) {
    throw std::runtime_error("is a zstd frame of unknown size or over 64 MB");
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(n));
  const std::size_t got = ZSTD_decompress(out.data(), out.size(), data, size);
  if (ZSTD_isError(got) || got != out.size()) throw std::runtime_error("does not decompress as zstd");
  return out;
}

}  // namespace driftlab
