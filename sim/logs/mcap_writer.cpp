// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/mcap_writer.h"

#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include "sim/config/build_info.h"

namespace driftlab {

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), temporary_(path + ".partial-" + std::to_string(::getpid())), options_(std::move(options)) {
  mcap_compress(options_.compression, {});  // an unknown compression is refused before anything is written
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw std::runtime_error(temporary_ + ": cannot be created");
  put(std::vector<std::uint8_t>(kMcapMagic, kMcapMagic + kMcapMagicBytes));
  McapBytes header, record;
  header.string(options_.profile);
  header.string(std::string("driftlab ") + driftlab_version());
  record.record(McapOp::kHeader, header);
  put(record.data());
}

McapWriter::~McapWriter() {
  if (file_) {
    std::fclose(file_);
    std::error_code error;
    std::filesystem::remove(temporary_, error);
  }
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (schema_records_.size() >= 65535) throw std::length_error("an MCAP file holds at most 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  McapBytes content;
  content.u16(id);
  content.string(name);
  content.string(encoding);
  content.string(data);  // uint32 length-prefixed bytes, as a string is
  McapBytes record;
  record.record(McapOp::kSchema, content);
  schema_records_.push_back(record);
  schema_in_file_.push_back(false);
  return id;
}

std::uint16_t McapWriter::add_channel(const std::string& topic, const std::string& message_encoding, std::uint16_t schema_id,
                                      const std::map<std::string, std::string>& metadata) {
  if (channel_records_.size() >= 65535) throw std::length_error("an MCAP file holds at most 65535 channels");
  if (schema_id == 0 || schema_id > schema_records_.size()) throw std::invalid_argument("add_channel: no schema " + std::to_string(schema_id));
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  McapBytes content;
  content.u16(id);
  content.u16(schema_id);
  content.string(topic);
  content.string(message_encoding);
  content.string_map(metadata);
  McapBytes record;
  record.record(McapOp::kChannel, content);
  channel_records_.push_back(record);
  channel_schema_.push_back(schema_id);
  channel_in_file_.push_back(false);
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns, const std::uint8_t* data,
                       std::size_t size) {
  if (channel_id == 0 || channel_id > channel_records_.size()) throw std::invalid_argument("write: no channel " + std::to_string(channel_id));
  const std::size_t channel = channel_id - 1u;
  // A channel's schema and the channel itself go first into the chunk that first uses them.
  if (!channel_in_file_[channel]) {
    const std::size_t schema = channel_schema_[channel] - 1u;
    if (!schema_in_file_[schema]) chunk_.records.raw(schema_records_[schema].data()), schema_in_file_[schema] = true;
    chunk_.records.raw(channel_records_[channel].data());
    channel_in_file_[channel] = true;
  }
  McapBytes message;
  message.u16(channel_id);
  message.u32(static_cast<std::uint32_t>(channel_counts_[channel_id]));  // sequence: the channel's count so far
  message.u64(log_time_ns);
  message.u64(publish_time_ns);
  message.raw(data, size);
  const bool first = chunk_.index.empty();
  chunk_.index[channel_id].emplace_back(log_time_ns, chunk_.records.size());
  chunk_.records.record(McapOp::kMessage, message);
  chunk_.start_ns = first ? log_time_ns : std::min(chunk_.start_ns, log_time_ns);
  chunk_.end_ns = first ? log_time_ns : std::max(chunk_.end_ns, log_time_ns);
  first_ns_ = messages_ == 0 ? log_time_ns : std::min(first_ns_, log_time_ns);
  last_ns_ = messages_ == 0 ? log_time_ns : std::max(last_ns_, log_time_ns);
  ++messages_;
  ++channel_counts_[channel_id];
  if (chunk_.records.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) throw std::runtime_error(temporary_ + ": cannot be written");
  if (in_summary_) {
    summary_crc_ = mcap_crc32(bytes.data(), bytes.size(), summary_crc_);
  } else {
    data_crc_ = mcap_crc32(bytes.data(), bytes.size(), data_crc_);
  }
  written_ += bytes.size();
}

void McapWriter::flush_chunk() {
  if (chunk_.records.size() == 0) return;
  const std::vector<std::uint8_t> compressed = mcap_compress(options_.compression, chunk_.records.data());
  McapBytes content, record;
  content.u64(chunk_.start_ns);
  content.u64(chunk_.end_ns);
  content.u64(chunk_.records.size());
  content.u32(mcap_crc32(chunk_.records.data().data(), chunk_.records.size()));
  content.string(options_.compression);
  content.u64(compressed.size());
  content.raw(compressed);
  record.record(McapOp::kChunk, content);
  const std::uint64_t chunk_start = written_;
  put(record.data());
  const std::uint64_t chunk_length = written_ - chunk_start, indexes_start = written_;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  for (const auto& [channel, entries] : chunk_.index) {
    McapBytes index, index_record;
    index.u16(channel);
    index.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time_ns, offset] : entries) index.u64(time_ns), index.u64(offset);
    index_record.record(McapOp::kMessageIndex, index);
    index_offsets[channel] = written_;
    put(index_record.data());
  }
  McapBytes chunk_index;
  chunk_index.u64(chunk_.start_ns);
  chunk_index.u64(chunk_.end_ns);
  chunk_index.u64(chunk_start);
  chunk_index.u64(chunk_length);
  chunk_index.id_map(index_offsets);
  chunk_index.u64(written_ - indexes_start);
  chunk_index.string(options_.compression);
  chunk_index.u64(compressed.size());
  chunk_index.u64(chunk_.records.size());
  chunk_indexes_.record(McapOp::kChunkIndex, chunk_index);
  ++chunks_;
  chunk_ = Chunk{};
}

void McapWriter::close() {
  flush_chunk();
  McapBytes data_end, record;
  data_end.u32(data_crc_);
  record.record(McapOp::kDataEnd, data_end);
  put(record.data());
  if (!options_.summary) chunk_indexes_ = McapBytes{}, schema_records_.clear(), channel_records_.clear();
  // The summary, grouped by opcode, and where each group lies.
  in_summary_ = true;
  const std::uint64_t summary_start = written_;
  std::vector<std::pair<McapOp, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](McapOp op, const std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    groups.push_back({op, {written_, bytes.size()}});
    put(bytes);
  };
  McapBytes schemas, channels;
  for (const McapBytes& r : schema_records_) schemas.raw(r.data());
  for (const McapBytes& r : channel_records_) channels.raw(r.data());
  group(McapOp::kSchema, schemas.data());
  group(McapOp::kChannel, channels.data());
  group(McapOp::kChunkIndex, chunk_indexes_.data());
  McapBytes statistics, statistics_record;
  statistics.u64(messages_);
  statistics.u16(static_cast<std::uint16_t>(schema_records_.size()));
  statistics.u32(static_cast<std::uint32_t>(channel_records_.size()));
  statistics.u32(0);  // attachments
  statistics.u32(0);  // metadata
  statistics.u32(chunks_);
  statistics.u64(first_ns_);
  statistics.u64(last_ns_);
  statistics.id_map(channel_counts_);
  statistics_record.record(McapOp::kStatistics, statistics);
  if (options_.summary) group(McapOp::kStatistics, statistics_record.data());
  const std::uint64_t summary_offset_start = written_;
  for (const auto& [op, place] : groups) {
    McapBytes offset, offset_record;
    offset.u8(static_cast<std::uint8_t>(op));
    offset.u64(place.first);
    offset.u64(place.second);
    offset_record.record(McapOp::kSummaryOffset, offset);
    put(offset_record.data());
  }
  // The footer: its CRC covers the summary up to and including summary_offset_start.
  McapBytes footer_head;
  footer_head.u8(static_cast<std::uint8_t>(McapOp::kFooter));
  footer_head.u64(20);
  footer_head.u64(groups.empty() ? 0 : summary_start);
  footer_head.u64(groups.empty() ? 0 : summary_offset_start);
  put(footer_head.data());
  McapBytes tail;
  tail.u32(groups.empty() ? 0 : summary_crc_);
  tail.raw(reinterpret_cast<const std::uint8_t*>(kMcapMagic), kMcapMagicBytes);
  put(tail.data());
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code error;
  if (!flushed || !closed) {
    std::filesystem::remove(temporary_, error);
    throw std::runtime_error(temporary_ + ": cannot be written");
  }
  std::filesystem::rename(temporary_, path_, error);
  if (error) {
    std::filesystem::remove(temporary_, error);
    throw std::runtime_error(path_ + ": cannot be written (" + error.message() + ")");
  }
}

}  // namespace driftlab
