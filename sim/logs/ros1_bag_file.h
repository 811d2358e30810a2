// SPDX-License-Identifier: Apache-2.0
// A ROS 1 bag (format 2.0) read by driftlab itself. Opening walks the
// top-level records (header length, fields name=value, data length, data, each
// checked against what holds it; the bag header's index position and each
// chunk info's chunk position: where a record begins) and takes the
// connections and each chunk's message counts from the bag's index (its
// connection and chunk info records), so that a bag opens without
// decompressing a chunk; a bag without its index is counted chunk by chunk.
// Reading decompresses only the chunks that hold the connections asked for,
// walks their records with the same checks, and holds each chunk to its
// chunk info's counts, so every count a reader sizes work by is the bag's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/logs/lz4_frame.h"

namespace driftlab {

struct Ros1Connection {
  std::string topic, type, md5sum;
  std::size_t messages = 0;
};

class Ros1BagFile {
 public:
  // Throws ConfigError naming the file and the byte offset of the first fault.
  explicit Ros1BagFile(std::string path);

  const std::map<std::uint32_t, Ros1Connection>& connections() const { return connections_; }

  // Every message of `wanted` connections in file order: its receive time
  // (ns), connection and serialized bytes (valid for the call). Throws
  // ConfigError at the byte of a fault in a chunk it decompresses.
  using MessageVisitor = std::function<void(std::int64_t receive_ns, std::uint32_t connection, const std::uint8_t* data, std::size_t size)>;
  void read(const std::set<std::uint32_t>& wanted, const MessageVisitor& visit) const;

 private:
  struct Chunk {
    std::uint64_t offset = 0;       // of the chunk record, for errors
    std::uint64_t data_offset = 0;  // of its compressed bytes
    std::uint32_t data_bytes = 0;
    std::string compression;  // none, bz2 or lz4
    std::uint32_t bytes = 0;  // decompressed
    std::map<std::uint32_t, std::size_t> counts;  // messages by connection
  };
  // A record header's fields, name and value, viewing the bytes they were parsed from.
  struct Fields {
    std::vector<std::pair<std::string_view, std::string_view>> entries;
    const std::string_view* find(std::string_view name) const;  // the last of that name, as ros::Header keeps
  };
  using ConnectionVisitor = std::function<void(const Fields& header, const char* data, std::uint32_t data_bytes)>;

  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const;
  void walk();
  void parse_fields(const char* p, std::uint64_t n, std::uint64_t offset, Fields* out) const;
  std::uint8_t op_of(const Fields& f, std::uint64_t offset) const;
  template <typename T>
  T number(const Fields& f, const char* name, std::uint64_t offset) const;
  void read_bytes_into(std::uint64_t at, std::uint64_t n, std::vector<char>* bytes) const;
  const std::vector<char>& decompressed(const Chunk& chunk, bool verify) const;
  std::map<std::uint32_t, std::size_t> walk_chunk(const Chunk& chunk, const std::vector<char>& data, const std::set<std::uint32_t>* wanted,
                                                  const MessageVisitor* visit, const ConnectionVisitor* on_connection) const;
  void add_connection(const Fields& header, const char* data, std::uint32_t data_bytes, std::uint64_t offset);

  std::string path_;
  mutable std::ifstream in_;
  std::uint64_t size_ = 0;
  std::map<std::uint32_t, Ros1Connection> connections_;
  std::vector<Chunk> chunks_;
  bool checksums_checked_ = false;  // every chunk decompressed once (a bag without its index), its LZ4 checksum checked
  mutable std::vector<char> compressed_buffer_, chunk_buffer_;  // reused from chunk to chunk
  mutable Lz4FrameDecoder lz4_;
};

}  // namespace driftlab
