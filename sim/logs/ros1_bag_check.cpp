// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros1_bag_check.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include "sim/config/config_error.h"

namespace driftlab {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicBytes = 13;
constexpr std::uint64_t kMostChunkBytes = 256u << 20;  // rosbag writes 768 KB chunks
constexpr std::uint32_t kMostFieldBytes = 1'000'000;   // what ros::Header::parse itself refuses beyond
// Record kinds (the header's op field).
constexpr std::uint8_t kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06,
                       kConnection = 0x07;

std::uint32_t u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // little-endian, as the format and every machine driftlab builds on
  return v;
}

class Checker {
 public:
  explicit Checker(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const {
    throw ConfigError({path_, 0, 0}, "is not a well-formed ROS 1 bag: at byte " + std::to_string(offset) + ", " + what);
  }

  // The fields of a record header (or of a connection's data) of `n` bytes at p.
  std::map<std::string, std::string> fields(const char* p, std::uint64_t n, std::uint64_t offset) const {
    std::map<std::string, std::string> out;
    std::uint64_t at = 0;
    while (at < n) {
      if (n - at < 4) fail(offset + at, "a header field's length is cut off");
      const std::uint32_t length = u32(p + at);
      at += 4;
      if (length > n - at || length > kMostFieldBytes) fail(offset + at, "a header field runs past its header");
      const char* field = p + at;
      const char* equals = static_cast<const char*>(std::memchr(field, '=', length));
      if (!equals) fail(offset + at, "a header field has no '='");
      out[std::string(field, static_cast<std::size_t>(equals - field))] = std::string(equals + 1, field + length);
      at += length;
    }
    return out;
  }

  std::uint8_t op_of(const std::map<std::string, std::string>& f, std::uint64_t offset) const {
    const auto op = f.find("op");
    if (op == f.end() || op->second.size() != 1) fail(offset, "a record has no op field");
    return static_cast<std::uint8_t>(op->second[0]);
  }

  template <typename T>
  T number(const std::map<std::string, std::string>& f, const char* name, std::uint64_t offset) const {
    const auto field = f.find(name);
    if (field == f.end() || field->second.size() != sizeof(T)) fail(offset, std::string("a record's ") + name + " field is missing or of the wrong size");
    T v;
    std::memcpy(&v, field->second.data(), sizeof(T));
    return v;
  }

  // The records inside a chunk's (decompressed) data: where each begins.
  std::set<std::uint32_t> chunk_records(const std::vector<char>& data, std::uint64_t chunk_offset) const {
    std::set<std::uint32_t> starts;
    std::uint64_t at = 0;
    while (at < data.size()) {
      const std::uint64_t left = data.size() - at;
      if (left < 4) fail(chunk_offset, "a record inside a chunk is cut off");
      const std::uint32_t header_length = u32(data.data() + at);
      if (header_length > left - 4) fail(chunk_offset, "a record's header inside a chunk runs past the chunk");
      const auto f = fields(data.data() + at + 4, header_length, chunk_offset);
      const std::uint8_t op = op_of(f, chunk_offset);
      if (op != kMessageData && op != kConnection) fail(chunk_offset, "a chunk holds a record other than a message or a connection");
      const std::uint64_t data_at = at + 4 + header_length;
      if (data.size() - data_at < 4) fail(chunk_offset, "a record's data length inside a chunk is cut off");
      const std::uint32_t data_length = u32(data.data() + data_at);
      if (data_length > data.size() - data_at - 4) fail(chunk_offset, "a record's data inside a chunk runs past the chunk");
      if (op == kConnection) fields(data.data() + data_at + 4, data_length, chunk_offset);  // a connection's data is a header too
      starts.insert(static_cast<std::uint32_t>(at));
      at = data_at + 4 + data_length;
    }
    return starts;
  }

  std::vector<char> decompressed(const std::map<std::string, std::string>& f, std::vector<char> data, std::uint64_t offset) const {
    const auto compression = f.find("compression");
    const std::uint32_t size = number<std::uint32_t>(f, "size", offset);
    if (compression == f.end()) fail(offset, "a chunk has no compression field");
    if (size > kMostChunkBytes) fail(offset, "a chunk of " + std::to_string(size) + " bytes, over the 256 MB driftlab reads");
    if (compression->second == "none") {
      if (size != data.size()) fail(offset, "an uncompressed chunk's size differs from its data");
      return data;
    }
    std::vector<char> out(size);
    if (compression->second == "bz2") {
      unsigned int length = size;
      if (BZ2_bzBuffToBuffDecompress(out.data(), &length, data.data(), static_cast<unsigned int>(data.size()), 0, 0) != BZ_OK ||
          length != size) {
        fail(offset, "a bz2 chunk does not decompress to its size");
      }
    } else if (compression->second == "lz4") {
      unsigned int length = size;
      if (roslz4_buffToBuffDecompress(data.data(), static_cast<unsigned int>(data.size()), out.data(), &length) != ROSLZ4_OK ||
          length != size) {
        fail(offset, "an lz4 chunk does not decompress to its size");
      }
    } else {
      fail(offset, "a chunk compressed as '" + compression->second + "', which rosbag does not read");
    }
    return out;
  }

  void run() {
    std::ifstream in(path_, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
    in.seekg(0);
    char magic[kMagicBytes];
    if (size < kMagicBytes || !in.read(magic, kMagicBytes) || std::memcmp(magic, kMagic, kMagicBytes) != 0) fail(0, "no #ROSBAG V2.0 line");
    const auto read = [&](std::uint64_t at, std::uint64_t n) {
      std::vector<char> bytes(static_cast<std::size_t>(n));
      in.seekg(static_cast<std::streamoff>(at));
      if (!in.read(bytes.data(), static_cast<std::streamsize>(n))) fail(at, "the file ends inside a record");
      return bytes;
    };
    std::set<std::uint64_t> starts, chunks;
    std::vector<std::uint64_t> chunk_positions;
    std::uint64_t index_position = 0;
    bool header_seen = false;
    std::set<std::uint32_t> last_chunk_records;
    std::uint64_t at = kMagicBytes;
    while (at < size) {
      if (size - at < 4) fail(at, "a record's header length is cut off");
      const std::uint32_t header_length = u32(read(at, 4).data());
      if (header_length > size - at - 4) fail(at, "a record's header runs past the end of the file");
      const auto f = fields(read(at + 4, header_length).data(), header_length, at + 4);
      const std::uint8_t op = op_of(f, at);
      const std::uint64_t data_at = at + 4 + header_length;
      if (size - data_at < 4) fail(data_at, "a record's data length is cut off");
      const std::uint32_t data_length = u32(read(data_at, 4).data());
      if (data_length > size - data_at - 4) fail(data_at, "a record's data runs past the end of the file");
      starts.insert(at);
      switch (op) {
        case kBagHeader:
          if (header_seen || at != kMagicBytes) fail(at, "a bag header that is not the first record");
          header_seen = true;
          index_position = number<std::uint64_t>(f, "index_pos", at);
          break;
        case kChunk:
          if (data_length > kMostChunkBytes) fail(at, "a chunk of over 256 MB");
          chunks.insert(at);
          last_chunk_records = chunk_records(decompressed(f, read(data_at + 4, data_length), at), at);
          break;
        case kIndexData: {
          const std::uint32_t count = number<std::uint32_t>(f, "count", at);
          if (static_cast<std::uint64_t>(count) * 12 != data_length) fail(at, "an index's count differs from its data");
          const std::vector<char> entries = read(data_at + 4, data_length);
          for (std::uint32_t i = 0; i < count; ++i) {
            if (!last_chunk_records.count(u32(entries.data() + 12 * i + 8))) fail(at, "an index entry points inside no message of its chunk");
          }
          break;
        }
        case kChunkInfo:
          chunk_positions.push_back(number<std::uint64_t>(f, "chunk_pos", at));
          break;
        case kConnection:
          fields(read(data_at + 4, data_length).data(), data_length, data_at + 4);
          break;
        default:
          fail(at, "a record of op " + std::to_string(op) + " at the top level");
      }
      at = data_at + 4 + data_length;
    }
    if (!header_seen) fail(kMagicBytes, "no bag header record");
    if (index_position != 0 && !starts.count(index_position)) fail(kMagicBytes, "the bag header's index position is no record's start");
    for (std::uint64_t position : chunk_positions) {
      if (!chunks.count(position)) fail(position, "a chunk info points where no chunk begins");
    }
  }

 private:
  std::string path_;
};

}  // namespace

void check_ros1_bag_structure(const std::string& path) { Checker(path).run(); }

}  // namespace driftlab
