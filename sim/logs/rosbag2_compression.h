// SPDX-License-Identifier: Apache-2.0
// rosbag2's compression (metadata.yaml's compression_format: zstd):
//   FILE     each file of the bag is one zstd stream of a .db3 or .mcap file
//            (NAME_0.db3.zstd): decompressed, a file at a time, into a
//            temporary folder that lives as long as the reader;
//   MESSAGE  each message's bytes are a zstd frame of its CDR.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace driftlab {

inline constexpr std::uint64_t kMostDecompressedBagBytes = 16ull << 30;  // a file, decompressed

class DecompressedBagFiles {
 public:
  // Throws ConfigError naming the file for one that is not a zstd stream, is
  // truncated, or would pass kMostDecompressedBagBytes.
  explicit DecompressedBagFiles(const std::vector<std::string>& compressed);
  ~DecompressedBagFiles();
  DecompressedBagFiles(const DecompressedBagFiles&) = delete;
  DecompressedBagFiles& operator=(const DecompressedBagFiles&) = delete;
  const std::vector<std::string>& paths() const { return paths_; }  // in the order given

 private:
  std::string folder_;
  std::vector<std::string> paths_;
};

// One message's zstd frame decompressed; std::runtime_error (for the reader
// to put at its message) for bytes that are not one, or that would pass
// kMostBagMessageBytes.
std::vector<std::uint8_t> zstd_message(const void* data, std::size_t size);

}  // namespace driftlab
