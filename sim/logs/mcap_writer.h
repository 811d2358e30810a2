// SPDX-License-Identifier: Apache-2.0
// An MCAP file written as the reference writers write it: the header, the
// messages in chunks (compressed with zstd, lz4 or not at all, each with its
// CRC) each followed by its message indexes, the data end with the data
// section's CRC, and a summary (schemas, channels, chunk indexes,
// statistics with each channel's message count) with its offsets and CRC,
// so that any reader can use the index or scan the file. Written to a
// temporary file beside the target and renamed on close: a run that fails
// leaves nothing that passes for a bag.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "sim/logs/mcap_format.h"

namespace driftlab {

struct McapWriterOptions {
  std::string profile = "ros2";  // "ros1" or "ros2" (the registry's well-known profiles)
  std::string compression = "zstd";
  std::size_t chunk_bytes = 768 * 1024;  // a chunk is closed once its records pass this
  bool summary = true;  // false: no summary or indexes (as a recorder killed before closing leaves a file to scan)
};

class McapWriter {
 public:
  // Throws std::runtime_error when `path`'s temporary cannot be created.
  McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();  // without close(): the temporary is removed, `path` untouched
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // The ids to write with (from 1): a schema's data is its message definition.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(const std::string& topic, const std::string& message_encoding, std::uint16_t schema_id,
                            const std::map<std::string, std::string>& metadata = {});
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns, const std::uint8_t* data,
             std::size_t size);
  // Writes the rest and renames the file into place; throws std::runtime_error when it cannot.
  void close();

 private:
  struct Chunk {
    McapBytes records;
    std::uint64_t start_ns = 0, end_ns = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // channel: (log time, offset)
  };
  void put(const std::vector<std::uint8_t>& bytes);
  void flush_chunk();

  std::string path_, temporary_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t written_ = 0;
  std::uint32_t data_crc_ = 0;     // of every byte written, until the data end
  bool in_summary_ = false;
  std::uint32_t summary_crc_ = 0;  // of every byte from the summary on
  std::vector<McapBytes> schema_records_, channel_records_;  // for the summary (and the chunk that first uses each)
  std::vector<std::uint16_t> channel_schema_;
  std::vector<bool> schema_in_file_, channel_in_file_;
  Chunk chunk_;
  McapBytes chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t messages_ = 0, first_ns_ = 0, last_ns_ = 0;
  std::uint32_t chunks_ = 0;
};

}  // namespace driftlab
