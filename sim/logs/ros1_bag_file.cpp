// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros1_bag_file.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <bzlib.h>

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

}  // namespace

const std::string_view* Ros1BagFile::Fields::find(std::string_view name) const {
  for (auto entry = entries.rbegin(); entry != entries.rend(); ++entry) {
    if (entry->first == name) return &entry->second;
  }
  return nullptr;
}

Ros1BagFile::Ros1BagFile(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) { walk(); }

void Ros1BagFile::fail(std::uint64_t offset, const std::string& what) const {
  throw ConfigError({path_, 0, 0}, "is not a well-formed ROS 1 bag: at byte " + std::to_string(offset) + ", " + what);
}

void Ros1BagFile::parse_fields(const char* p, std::uint64_t n, std::uint64_t offset, Fields* out) const {
  out->entries.clear();
  std::uint64_t at = 0;
  while (at < n) {
    if (n - at < 4) fail(offset + at, "a header field's length is cut off");
    const std::uint32_t length = u32(p + at);
    at += 4;
    if (length > n - at || length > kMostFieldBytes) fail(offset + at, "a header field runs past its header");
    const char* field = p + at;
    const char* equals = static_cast<const char*>(std::memchr(field, '=', length));
    if (!equals) fail(offset + at, "a header field has no '='");
    out->entries.emplace_back(std::string_view(field, static_cast<std::size_t>(equals - field)),
                              std::string_view(equals + 1, static_cast<std::size_t>(field + length - equals - 1)));
    at += length;
  }
}

std::uint8_t Ros1BagFile::op_of(const Fields& f, std::uint64_t offset) const {
  const std::string_view* op = f.find("op");
  if (!op || op->size() != 1) fail(offset, "a record has no op field");
  return static_cast<std::uint8_t>((*op)[0]);
}

template <typename T>
T Ros1BagFile::number(const Fields& f, const char* name, std::uint64_t offset) const {
  const std::string_view* field = f.find(name);
  if (!field || field->size() != sizeof(T)) fail(offset, std::string("a record's ") + name + " field is missing or of the wrong size");
  T v;
  std::memcpy(&v, field->data(), sizeof(T));
  return v;
}

void Ros1BagFile::read_bytes_into(std::uint64_t at, std::uint64_t n, std::vector<char>* bytes) const {
  bytes->resize(static_cast<std::size_t>(n));
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(at));
  if (!in_.read(bytes->data(), static_cast<std::streamsize>(n))) fail(at, "the file ends inside a record");
}

// Into a buffer kept from chunk to chunk: a fresh 768 KB buffer a chunk cost
// more in page faults than the decompression.
const std::vector<char>& Ros1BagFile::decompressed(const Chunk& chunk, bool verify) const {
  read_bytes_into(chunk.data_offset, chunk.data_bytes, &compressed_buffer_);
  const std::vector<char>& data = compressed_buffer_;
  std::vector<char>* out = &chunk_buffer_;
  if (chunk.compression == "none") {
    if (chunk.bytes != data.size()) fail(chunk.offset, "an uncompressed chunk's size differs from its data");
    return data;
  }
  out->resize(chunk.bytes);
  if (chunk.compression == "bz2") {
    unsigned int length = chunk.bytes;
    if (BZ2_bzBuffToBuffDecompress(out->data(), &length, const_cast<char*>(data.data()), static_cast<unsigned int>(data.size()), 0, 0) !=
            BZ_OK ||
        length != chunk.bytes) {
      fail(chunk.offset, "a bz2 chunk does not decompress to its size");
    }
  } else if (chunk.compression == "lz4") {
    // roslz4 writes LZ4 frames, which liblz4 reads.
    const Lz4FrameDecoder::Result r = lz4_.decode(data.data(), data.size(), out->data(), out->size(), verify);
    if (!r.error.empty() || !r.finished || r.written != out->size()) fail(chunk.offset, "an lz4 chunk does not decompress to its size");
  } else {
    fail(chunk.offset, "a chunk compressed as '" + chunk.compression + "', which rosbag does not read");
  }
  return *out;
}

void Ros1BagFile::add_connection(const Fields& header, const char* data, std::uint32_t data_bytes, std::uint64_t offset) {
  Fields description;  // a connection's data is a header too
  parse_fields(data, data_bytes, offset, &description);
  const std::uint32_t id = number<std::uint32_t>(header, "conn", offset);
  const std::string_view* topic = header.find("topic");
  const std::string_view* type = description.find("type");
  const std::string_view* md5sum = description.find("md5sum");
  if (!topic || !type || !md5sum) fail(offset, "a connection without its topic, type or md5sum");
  Ros1Connection connection{std::string(*topic), std::string(*type), std::string(*md5sum), 0};
  const auto [known, added] = connections_.emplace(id, connection);
  // A bag repeats each connection in its index section.
  if (!added && (known->second.topic != connection.topic || known->second.type != connection.type)) {
    fail(offset, "two connection records of connection " + std::to_string(id) + " differ");
  }
}

// The records inside a chunk's (decompressed) data, each checked against the
// chunk; the messages of `wanted` connections handed to `visit`, connection
// records to `on_connection`. Returns the messages it holds by connection.
std::map<std::uint32_t, std::size_t> Ros1BagFile::walk_chunk(const Chunk& chunk, const std::vector<char>& data,
                                                             const std::set<std::uint32_t>* wanted, const MessageVisitor* visit,
                                                             const ConnectionVisitor* on_connection) const {
  std::map<std::uint32_t, std::size_t> counts;
  Fields f;
  std::uint64_t at = 0;
  const std::uint64_t offset = chunk.offset;
  while (at < data.size()) {
    const std::uint64_t left = data.size() - at;
    if (left < 4) fail(offset, "a record inside a chunk is cut off");
    const std::uint32_t header_length = u32(data.data() + at);
    if (header_length > left - 4) fail(offset, "a record's header inside a chunk runs past the chunk");
    parse_fields(data.data() + at + 4, header_length, offset, &f);
    const std::uint8_t op = op_of(f, offset);
    if (op != kMessageData && op != kConnection) fail(offset, "a chunk holds a record other than a message or a connection");
    const std::uint64_t data_at = at + 4 + header_length;
    if (data.size() - data_at < 4) fail(offset, "a record's data length inside a chunk is cut off");
    const std::uint32_t data_length = u32(data.data() + data_at);
    if (data_length > data.size() - data_at - 4) fail(offset, "a record's data inside a chunk runs past the chunk");
    const char* record_data = data.data() + data_at + 4;
    if (op == kConnection && on_connection) (*on_connection)(f, record_data, data_length);
    if (op == kMessageData) {
      const auto time = number<std::uint64_t>(f, "time", offset);  // seconds, then nanoseconds, each 32 bits
      const std::uint32_t connection = number<std::uint32_t>(f, "conn", offset);
      ++counts[connection];
      if (wanted && wanted->count(connection)) {
        const std::int64_t receive_ns = static_cast<std::int64_t>(time & 0xffffffffu) * 1'000'000'000 + static_cast<std::int64_t>(time >> 32);
        (*visit)(receive_ns, connection, reinterpret_cast<const std::uint8_t*>(record_data), data_length);
      }
    }
    at = data_at + 4 + data_length;
  }
  return counts;
}

// Long: one pass over the top-level records, each kind checked in its case,
// then the index's counts given to the chunks (or each chunk counted).
void Ros1BagFile::walk() {
  in_.seekg(0, std::ios::end);
  size_ = in_ ? static_cast<std::uint64_t>(in_.tellg()) : 0;
  in_.seekg(0);
  char magic[kMagicBytes];
  if (size_ < kMagicBytes || !in_.read(magic, kMagicBytes) || std::memcmp(magic, kMagic, kMagicBytes) != 0) fail(0, "no #ROSBAG V2.0 line");
  std::set<std::uint64_t> starts;
  std::map<std::uint64_t, std::size_t> chunk_at;  // a chunk's offset: its place in chunks_
  std::map<std::uint64_t, std::map<std::uint32_t, std::size_t>> chunk_infos;  // by chunk offset
  std::uint64_t index_position = 0;
  bool header_seen = false;
  std::vector<char> header, record_data;
  Fields f;
  std::uint64_t at = kMagicBytes;
  while (at < size_) {
    if (size_ - at < 4) fail(at, "a record's header length is cut off");
    read_bytes_into(at, 4, &header);
    const std::uint32_t header_length = u32(header.data());
    if (header_length > size_ - at - 4) fail(at, "a record's header runs past the end of the file");
    read_bytes_into(at + 4, header_length, &header);
    parse_fields(header.data(), header_length, at + 4, &f);
    const std::uint8_t op = op_of(f, at);
    const std::uint64_t data_at = at + 4 + header_length;
    if (size_ - data_at < 4) fail(data_at, "a record's data length is cut off");
    read_bytes_into(data_at, 4, &record_data);
    const std::uint32_t data_length = u32(record_data.data());
    if (data_length > size_ - data_at - 4) fail(data_at, "a record's data runs past the end of the file");
    starts.insert(at);
    switch (op) {
      case kBagHeader:
        if (header_seen || at != kMagicBytes) fail(at, "a bag header that is not the first record");
        header_seen = true;
        index_position = number<std::uint64_t>(f, "index_pos", at);
        break;
      case kChunk: {
        if (data_length > kMostChunkBytes) fail(at, "a chunk of over 256 MB");
        Chunk chunk{at, data_at + 4, data_length, "", 0, {}};
        const std::string_view* compression = f.find("compression");
        chunk.bytes = number<std::uint32_t>(f, "size", at);
        if (!compression) fail(at, "a chunk has no compression field");
        if (chunk.bytes > kMostChunkBytes) fail(at, "a chunk of " + std::to_string(chunk.bytes) + " bytes, over the 256 MB driftlab reads");
        chunk.compression = std::string(*compression);
        if (chunk.compression != "none" && chunk.compression != "bz2" && chunk.compression != "lz4") {
          fail(at, "a chunk compressed as '" + chunk.compression + "', which rosbag does not read");
        }
        chunk_at[at] = chunks_.size();
        chunks_.push_back(std::move(chunk));
        break;
      }
      case kIndexData:
        if (static_cast<std::uint64_t>(number<std::uint32_t>(f, "count", at)) * 12 != data_length) fail(at, "an index's count differs from its data");
        break;
      case kChunkInfo: {
        const std::uint64_t position = number<std::uint64_t>(f, "chunk_pos", at);
        const std::uint32_t count = number<std::uint32_t>(f, "count", at);
        if (static_cast<std::uint64_t>(count) * 8 != data_length) fail(at, "a chunk info's count differs from its data");
        if (chunk_infos.count(position)) fail(at, "a second chunk info for the chunk at byte " + std::to_string(position));
        read_bytes_into(data_at + 4, data_length, &record_data);
        std::map<std::uint32_t, std::size_t>& counts = chunk_infos[position];
        for (std::uint32_t i = 0; i < count; ++i) {
          const std::uint32_t messages = u32(record_data.data() + 8 * i + 4);
          if (messages > 0) counts[u32(record_data.data() + 8 * i)] += messages;
        }
        break;
      }
      case kConnection:
        read_bytes_into(data_at + 4, data_length, &record_data);
        add_connection(f, record_data.data(), data_length, data_at + 4);
        break;
      default:
        fail(at, "a record of op " + std::to_string(op) + " at the top level");
    }
    at = data_at + 4 + data_length;
  }
  if (!header_seen) fail(kMagicBytes, "no bag header record");
  if (index_position != 0 && !starts.count(index_position)) fail(kMagicBytes, "the bag header's index position is no record's start");
  for (const auto& [position, counts] : chunk_infos) {
    const auto chunk = chunk_at.find(position);
    if (chunk == chunk_at.end()) fail(position, "a chunk info points where no chunk begins");
    chunks_[chunk->second].counts = counts;
  }
  if (chunk_infos.size() != chunks_.size()) {
    // No index (a recording cut short, or one written without it): each chunk counted.
    for (Chunk& chunk : chunks_) {
      const ConnectionVisitor add = [&](const Fields& h, const char* d, std::uint32_t n) { add_connection(h, d, n, chunk.offset); };
      chunk.counts = walk_chunk(chunk, decompressed(chunk, true), nullptr, nullptr, &add);
    }
    checksums_checked_ = true;
  }
  for (const Chunk& chunk : chunks_) {
    for (const auto& [id, count] : chunk.counts) {
      const auto connection = connections_.find(id);
      if (connection == connections_.end()) fail(chunk.offset, "messages of connection " + std::to_string(id) + ", which no connection record describes");
      connection->second.messages += count;
    }
  }
}

void Ros1BagFile::read(const std::set<std::uint32_t>& wanted, const MessageVisitor& visit) const {
  for (const Chunk& chunk : chunks_) {
    bool holds = false;
    for (std::uint32_t id : wanted) holds = holds || chunk.counts.count(id) > 0;
    if (!holds) continue;
    if (walk_chunk(chunk, decompressed(chunk, !checksums_checked_), &wanted, &visit, nullptr) != chunk.counts) {
      fail(chunk.offset, "the chunk's messages differ from its chunk info's counts");
    }
  }
}

}  // namespace driftlab
