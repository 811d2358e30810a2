// SPDX-License-Identifier: Apache-2.0
// MCAP's building blocks, from the format's published specification (version
// 0): the magic, the record opcodes, little-endian fields, strings and maps,
// the CRC-32 it checks chunks and sections with, and chunk compression
// (none, zstd, lz4 frames). The reader and the writer (mcap_reader.h,
// mcap_writer.h) are made of these.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace driftlab {

inline constexpr char kMcapMagic[] = "\x89MCAP0\r\n";  // 8 bytes, at the start and the end
inline constexpr std::size_t kMcapMagicBytes = 8;

enum class McapOp : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A, kStatistics = 0x0B,
  kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// The most a chunk may hold uncompressed, and a record outside one: far past
// any writer's chunk (the reference writers' default is 768 KiB), well
// below what would exhaust memory.
inline constexpr std::uint64_t kMostMcapChunkBytes = 1ull << 30;

// CRC-32 (IEEE 802.3, as zlib computes it), continued from `crc`.
std::uint32_t mcap_crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

// Little-endian fields read from a span of bytes that lies at `origin` in the
// file, so that an error can name the byte: each read past the end throws
// McapError at the offset of the field.
class McapError : public std::runtime_error {
 public:
  McapError(std::uint64_t offset, const std::string& what) : std::runtime_error(what), offset_(offset) {}
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

class McapCursor {
 public:
  McapCursor(const std::uint8_t* data, std::size_t size, std::uint64_t origin) : data_(data), size_(size), origin_(origin) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  std::string string();  // uint32 length, then the bytes
  // uint32 (or, `long_length`, uint64) length, then the bytes, returned in place.
  const std::uint8_t* bytes(std::size_t* size, bool long_length = false);
  const std::uint8_t* take(std::size_t size);  // the next `size` bytes
  std::map<std::string, std::string> string_map();
  std::map<std::uint16_t, std::uint64_t> id_map();  // Map<uint16, uint64>
  McapCursor block();  // a uint32 length, then that many bytes read as fields of their own (a map's, an array's)
  std::size_t left() const { return size_ - at_; }
  std::uint64_t offset() const { return origin_ + at_; }  // in the file

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
  std::uint64_t origin_;
};

// Appends little-endian fields to a byte vector.
class McapBytes {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void string(const std::string& s);
  void raw(const std::uint8_t* data, std::size_t size) { bytes_.insert(bytes_.end(), data, data + size); }
  void raw(const std::vector<std::uint8_t>& data) { raw(data.data(), data.size()); }
  void string_map(const std::map<std::string, std::string>& m);
  void id_map(const std::map<std::uint16_t, std::uint64_t>& m);
  // A record: opcode, uint64 length, the content.
  void record(McapOp op, const McapBytes& content);
  std::vector<std::uint8_t>& data() { return bytes_; }
  const std::vector<std::uint8_t>& data() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// A chunk's records compressed ("" none, "zstd", "lz4") and back. Decompressing
// checks the size the chunk states; an unknown compression, or data that does
// not decompress to it, is a McapError at `offset`.
std::vector<std::uint8_t> mcap_compress(const std::string& compression, const std::vector<std::uint8_t>& records);
std::vector<std::uint8_t> mcap_decompress(const std::string& compression, const std::uint8_t* data, std::size_t size,
                                          std::uint64_t uncompressed_size, std::uint64_t offset);

}  // namespace driftlab
