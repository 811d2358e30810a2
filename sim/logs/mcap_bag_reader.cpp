// SPDX-License-Identifier: Apache-2.0
// MCAP files (ROS 2's default bag storage since Jazzy, Foxglove's recorder)
// read as bags, from the format's specification (mcap_format.h). With a
// summary, its channels, schemas and statistics give the topics and its
// chunk indexes the chunks to read for a topic (only those that hold one of
// its channels); without one, the data section is scanned. Messages are
// CDR (the ros2 profile) or ROS 1 serialized (ros1), each decoded by the
// decoder of that bag format. Every chunk's CRC, and the summary's, is
// checked; a file that is truncated or corrupt is one line naming the byte.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/mcap_format.h"
#include "sim/logs/bag_message_decode.h"
#include "sim/logs/read_progress.h"
#include "sim/logs/serialized_messages.h"
#include "sim/logs/rosbag2_compression.h"

namespace driftlab {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMostMcapChannels = 65536;
constexpr std::size_t kFooterBytes = 1 + 8 + 20;  // opcode, length, summary_start, summary_offset_start, summary_crc

struct McapChannel {
  std::string topic, type, encoding;  // type in ROS 1 naming; encoding "cdr" or "ros1"
};

struct McapChunkPlace {
  std::uint64_t offset = 0, length = 0;   // the chunk record, opcode and length included
  std::vector<std::uint16_t> channels;    // those its message indexes name; empty: not known
};

// One MCAP file: its channels, the chunks (and loose messages) to read.
class McapFile {
 public:
  explicit McapFile(std::string path) : path_(std::move(path)) {
    in_.open(path_, std::ios::binary);
    size_ = fs::file_size(path_);
    if (size_ < 2 * kMcapMagicBytes + kFooterBytes) fail(size_, "ends at " + std::to_string(size_) + " bytes, before an MCAP file's footer");
    const std::vector<std::uint8_t> head = bytes_at(0, kMcapMagicBytes);
    if (std::memcmp(head.data(), kMcapMagic, kMcapMagicBytes) != 0) fail(0, "does not begin with MCAP's magic (\\x89MCAP0\\r\\n)");
    const std::vector<std::uint8_t> tail = bytes_at(size_ - kFooterBytes - kMcapMagicBytes, kFooterBytes + kMcapMagicBytes);
    if (std::memcmp(tail.data() + kFooterBytes, kMcapMagic, kMcapMagicBytes) != 0) {
      fail(size_ - kMcapMagicBytes, "does not end with MCAP's magic: truncated (a recording that was not closed?)");
    }
    McapCursor footer(tail.data(), kFooterBytes, size_ - kFooterBytes - kMcapMagicBytes);
    if (footer.u8() != static_cast<std::uint8_t>(McapOp::kFooter) || footer.u64() != 20) {
      fail(size_ - kFooterBytes - kMcapMagicBytes, "has no footer record before its closing magic");
    }
    const std::uint64_t summary_start = footer.u64(), summary_offset_start = footer.u64(), summary_crc = footer.u32();
    (void)summary_offset_start;
    const std::uint64_t footer_at = size_ - kFooterBytes - kMcapMagicBytes;
    if (summary_start != 0 && (summary_start < kMcapMagicBytes || summary_start > footer_at)) {
      fail(footer_at, "its footer puts the summary at byte " + std::to_string(summary_start) + ", outside the file");
    }
    if (summary_start != 0 && read_summary(summary_start, footer_at, summary_crc)) return;
    scan();
  }

  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::map<std::uint16_t, std::uint64_t>& counts() const { return counts_; }

  // Every message of these channels, with its log time, in the file's order.
  void read(const std::vector<std::uint16_t>& wanted, SerializedMessages* messages) {
    const auto want = [&](std::uint16_t id) { return std::find(wanted.begin(), wanted.end(), id) != wanted.end(); };
    for (const McapChunkPlace& chunk : chunks_) {
      if (!chunk.channels.empty() && std::none_of(chunk.channels.begin(), chunk.channels.end(), want)) continue;
      const std::vector<std::uint8_t> records = chunk_records(chunk.offset, chunk.length);
      for_each_record(records.data(), records.size(), 0, [&](McapOp op, McapCursor& c) {
        if (op == McapOp::kMessage) take_message(c, want, messages);
      });
    }
    for (const std::uint64_t at : loose_) {
      const std::vector<std::uint8_t> record = record_at(at);
      McapCursor c(record.data() + 9, record.size() - 9, at + 9);
      take_message(c, want, messages);
    }
  }

  [[noreturn]] void fail(std::uint64_t byte, const std::string& what) const {
    throw ConfigError({path_, 0, 0}, "byte " + std::to_string(byte) + ": " + what);
  }

 private:
  std::vector<std::uint8_t> bytes_at(std::uint64_t offset, std::uint64_t size) {
    if (offset > size_ || size > size_ - offset) fail(offset, "a record of " + std::to_string(size) + " bytes runs past the end of the file");
    std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size));
    if (!in_) fail(offset, "cannot be read");
    return out;
  }

  // The record at `offset` whole (opcode, length, content), its length bounded.
  std::vector<std::uint8_t> record_at(std::uint64_t offset) {
    const std::vector<std::uint8_t> head = bytes_at(offset, 9);
    McapCursor c(head.data(), 9, offset);
    c.u8();
    const std::uint64_t length = c.u64();
    if (length > kMostMcapChunkBytes) fail(offset, "a record of " + std::to_string(length) + " bytes, over the 1 GiB driftlab reads");
    return bytes_at(offset, 9 + length);
  }

  // Calls f(opcode, content) for each record of `data` (at `origin` in its
  // file or chunk), refusing a record that runs past the end.
  template <typename F>
  void for_each_record(const std::uint8_t* data, std::size_t size, std::uint64_t origin, F f) {
    McapCursor c(data, size, origin);
    try {
      while (c.left() > 0) {
        const auto op = static_cast<McapOp>(c.u8());
        std::size_t length = 0;
        const std::uint64_t at = c.offset();
        const std::uint8_t* content = c.bytes(&length, true);
        McapCursor record(content, length, at + 8);
        f(op, record);
      }
    } catch (const McapError& e) {
      fail(e.offset(), e.what());
    }
  }

  std::vector<std::uint8_t> chunk_records(std::uint64_t offset, std::uint64_t length) {
    const std::vector<std::uint8_t> record = record_at(offset);
    if (record[0] != static_cast<std::uint8_t>(McapOp::kChunk) || record.size() != length) {
      fail(offset, "the summary's chunk index points at no chunk here");
    }
    try {
      McapCursor c(record.data() + 9, record.size() - 9, offset + 9);
      c.u64(), c.u64();
      const std::uint64_t uncompressed_size = c.u64();
      const std::uint32_t crc = c.u32();
      const std::string compression = c.string();
      std::size_t compressed = 0;
      const std::uint64_t data_at = c.offset();
      const std::uint8_t* data = c.bytes(&compressed, true);
      std::vector<std::uint8_t> records = mcap_decompress(compression, data, compressed, uncompressed_size, data_at);
      if (crc != 0) {
        const std::uint32_t actual = mcap_crc32(records.data(), records.size());
        if (actual != crc) {
          fail(offset, "a chunk whose CRC (" + std::to_string(crc) + ") is not its records' (" + std::to_string(actual) + "): corrupt");
        }
      }
      return records;
    } catch (const McapError& e) {
      fail(e.offset(), e.what());
    }
  }

  void add_schema(McapCursor& c) {
    const std::uint16_t id = c.u16();
    const std::string name = c.string(), encoding = c.string();
    schemas_[id] = {name, encoding};
  }

  void add_channel(McapCursor& c, std::uint64_t at) {
    const std::uint16_t id = c.u16(), schema = c.u16();
    McapChannel channel;
    channel.topic = c.string();
    channel.encoding = c.string();
    c.string_map();
    const auto s = schemas_.find(schema);
    if (s == schemas_.end()) fail(at, "channel " + channel.topic + " names schema " + std::to_string(schema) + ", which no record before it defines");
    if (channel.encoding != "cdr" && channel.encoding != "ros1") {
      fail(at, "channel " + channel.topic + " is encoded as '" + channel.encoding + "'; driftlab reads cdr (ROS 2) and ros1");
    }
    channel.type = ros1_type_name(s->second.first);
    if (channels_.size() >= kMostMcapChannels) fail(at, "over 65536 channels");
    channels_[id] = channel;
  }

  // The summary: schemas, channels, chunk indexes, statistics. False when it
  // gives no channel's message count (then the file is scanned).
  bool read_summary(std::uint64_t start, std::uint64_t footer_at, std::uint64_t crc) {
    if (footer_at - start > kMostMcapChunkBytes) fail(start, "a summary of over 1 GiB");
    std::vector<std::uint8_t> summary = bytes_at(start, footer_at - start);
    if (crc != 0) {
      std::vector<std::uint8_t> footer_head = bytes_at(footer_at, 1 + 8 + 16);
      const std::uint32_t actual = mcap_crc32(footer_head.data(), footer_head.size(), mcap_crc32(summary.data(), summary.size()));
      if (actual != crc) fail(start, "the summary's CRC (" + std::to_string(crc) + ") is not its bytes' (" + std::to_string(actual) + "): corrupt");
    }
    bool have_counts = false;
    for_each_record(summary.data(), summary.size(), start, [&](McapOp op, McapCursor& c) {
      const std::uint64_t at = c.offset();
      if (op == McapOp::kSchema) add_schema(c);
      if (op == McapOp::kChannel) add_channel(c, at);
      if (op == McapOp::kChunkIndex) {
        c.u64(), c.u64();
        McapChunkPlace chunk;
        chunk.offset = c.u64();
        chunk.length = c.u64();
        for (const auto& [channel, offset] : c.id_map()) chunk.channels.push_back(channel);
        chunks_.push_back(chunk);
      }
      if (op == McapOp::kStatistics) {
        c.u64(), c.u16(), c.u32(), c.u32(), c.u32(), c.u32(), c.u64(), c.u64();
        counts_ = c.id_map();
        have_counts = !counts_.empty() || channels_.empty();
      }
    });
    if (!have_counts || (chunks_.empty() && !channels_.empty())) {
      // No counts, or no chunk index (messages outside chunks): the data section says.
      chunks_.clear(), counts_.clear(), channels_.clear(), schemas_.clear();
      return false;
    }
    return true;
  }

  // The data section, record by record: what the summary would have said.
  void scan() {
    std::uint64_t at = kMcapMagicBytes;
    const std::uint64_t end = size_ - kFooterBytes - kMcapMagicBytes;
    bool first = true;
    while (at < end) {
      const std::vector<std::uint8_t> head = bytes_at(at, 9);
      const auto op = static_cast<McapOp>(head[0]);
      if (first && op != McapOp::kHeader) fail(at, "the first record is not MCAP's header");
      first = false;
      if (op == McapOp::kDataEnd) break;
      const std::vector<std::uint8_t> record = record_at(at);
      McapCursor c(record.data() + 9, record.size() - 9, at + 9);
      try {
        if (op == McapOp::kSchema) add_schema(c);
        if (op == McapOp::kChannel) add_channel(c, at);
        if (op == McapOp::kMessage) {
          const std::uint16_t channel = c.u16();
          ++counts_[channel];
          loose_.push_back(at);
        }
        if (op == McapOp::kChunk) {
          McapChunkPlace chunk{at, record.size(), {}};
          const std::vector<std::uint8_t> records = chunk_records(at, record.size());
          for_each_record(records.data(), records.size(), 0, [&](McapOp inner, McapCursor& r) {
            if (inner == McapOp::kSchema) add_schema(r);
            if (inner == McapOp::kChannel) add_channel(r, at);
            if (inner == McapOp::kMessage) ++counts_[r.u16()];
          });
          chunks_.push_back(chunk);
        }
      } catch (const McapError& e) {
        fail(e.offset(), e.what());
      }
      at += record.size();
    }
  }

  void take_message(McapCursor& c, const std::function<bool(std::uint16_t)>& want, SerializedMessages* messages) {
    const std::uint16_t channel = c.u16();
    if (!want(channel)) return;
    c.u32();
    const std::uint64_t log_time = c.u64();
    c.u64();
    const std::size_t size = c.left();
    if (size > kMostBagMessageBytes) fail(c.offset(), "a message of over 64 MB");
    const std::uint8_t* data = c.take(size);
    const auto receive_ns = static_cast<std::int64_t>(std::min<std::uint64_t>(log_time, INT64_MAX));
    messages->add(receive_ns, channels_.at(channel).encoding == "cdr" ? MessageEncoding::kCdr : MessageEncoding::kRos1, data, size);
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::map<std::uint16_t, std::pair<std::string, std::string>> schemas_;  // name, encoding
  std::map<std::uint16_t, McapChannel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::vector<McapChunkPlace> chunks_;
  std::vector<std::uint64_t> loose_;  // messages outside chunks (unindexed files)
};

class McapBagReader : public BagReader {
 public:
  McapBagReader(const std::string& path, const Rosbag2Metadata* metadata) : BagReader(path) {
    std::vector<std::string> files{path};
    if (metadata) {
      files = metadata->files;
      zstd_messages_ = metadata->zstd_messages;
      if (metadata->zstd_files) {
        decompressed_ = std::make_unique<DecompressedBagFiles>(metadata->files);
        files = decompressed_->paths();
      }
    }
    std::map<std::string, BagTopic> topics;
    for (const std::string& file : files) {
      files_.push_back(std::make_unique<McapFile>(file));
      for (const auto& [id, channel] : files_.back()->channels()) {
        BagTopic& topic = topics[channel.topic];
        if (!topic.type.empty() && topic.type != channel.type) {
          throw ConfigError({file, 0, 0}, "topic " + channel.topic + " holds both " + topic.type + " and " + channel.type + " messages");
        }
        topic.name = channel.topic;
        topic.type = channel.type;
        const auto count = files_.back()->counts().find(id);
        if (count != files_.back()->counts().end()) topic.messages += count->second;
      }
    }
    for (auto& [name, topic] : topics) topics_.push_back(topic);
  }

  void for_each(const std::string& topic_name, const BagMessageVisitor& visit) override {
    const BagTopic* topic = readable_topic(topic_name);
    std::vector<BagMessage> decoded;
    ReadProgressReporter progress(path_ + ", topic " + topic_name, 2 * topic->messages);  // gathered, then decoded
    std::size_t done = 0;
    for (const std::unique_ptr<McapFile>& file : files_) {
      std::vector<std::uint16_t> wanted;
      for (const auto& [id, channel] : file->channels()) {
        if (channel.topic == topic_name) wanted.push_back(id);
      }
      if (wanted.empty()) continue;
      SerializedMessages serialized;
      file->read(wanted, &serialized);
      progress.at(2 * done + serialized.size());
      // In log-time order, as a bag plays: chunks may overlap in time.
      serialized.for_each_in_time_order([&](std::size_t index, std::int64_t receive_ns, MessageEncoding encoding, const std::uint8_t* data,
                                            std::size_t size) {
        progress.at(2 * done + serialized.size() + index);
        // Named only for an error: a long topic's messages build no strings.
        const auto where = [&] { return "topic " + topic_name + ", message " + std::to_string(index) + ": "; };
        decoded.clear();
        try {
          std::vector<std::uint8_t> decompressed;
          if (zstd_messages_) {
            decompressed = zstd_message(data, size);
            data = decompressed.data(), size = decompressed.size();
          }
          decode_bag_message(encoding, topic->type, receive_ns, data, size, &decoded);
        } catch (const ConfigError& e) {
          throw ConfigError({path_, 0, 0}, where() + "does not decode: " + e.message());
        } catch (const std::exception& e) {  // Fast CDR's, for bytes that end early, and zstd's
          throw ConfigError({path_, 0, 0}, where() + "does not decode as " + topic->type + ": " + e.what());
        }
        for (BagMessage& m : decoded) visit(m);
      });
      done += serialized.size();
    }
  }

 private:
  std::unique_ptr<DecompressedBagFiles> decompressed_;  // FILE-compressed: the copies read, removed with the reader
  bool zstd_messages_ = false;
  std::vector<std::unique_ptr<McapFile>> files_;
};

}  // namespace

std::unique_ptr<BagReader> open_mcap_bag(const std::string& path, const Rosbag2Metadata* metadata) {
  return std::make_unique<McapBagReader>(path, metadata);
}

}  // namespace driftlab
