// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/mcap_format.h"

#include <cstring>
#include <stdexcept>

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include "sim/logs/lz4_frame.h"

namespace driftlab {

std::uint32_t mcap_crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  // zlib takes lengths in uInt: feed it in slices.
  while (size > 0) {
    const std::size_t slice = std::min<std::size_t>(size, 1u << 30);
    crc = static_cast<std::uint32_t>(::crc32(crc, data, static_cast<uInt>(slice)));
    data += slice, size -= slice;
  }
  return crc;
}

const std::uint8_t* McapCursor::take(std::size_t size) {
  if (size > left()) {
    throw McapError(offset(), "ends " + std::to_string(size - left()) + " bytes short of a field of " + std::to_string(size) +
                                  " bytes (truncated or corrupt)");
  }
  const std::uint8_t* p = data_ + at_;
  at_ += size;
  return p;
}

std::uint8_t McapCursor::u8() { return *take(1); }

std::uint16_t McapCursor::u16() {
  const std::uint8_t* p = take(2);
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

std::uint32_t McapCursor::u32() {
  const std::uint8_t* p = take(4);
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16) |
         (static_cast<std::uint32_t>(p[3]) << 24);
}

std::uint64_t McapCursor::u64() {
  const std::uint64_t low = u32();
  return low | (static_cast<std::uint64_t>(u32()) << 32);
}

const std::uint8_t* McapCursor::bytes(std::size_t* size, bool long_length) {
  const std::uint64_t at = offset();
  const std::uint64_t n = long_length ? u64() : u32();
  if (n > left()) throw McapError(at, "a length of " + std::to_string(n) + " bytes runs past its record's " + std::to_string(left()));
  *size = static_cast<std::size_t>(n);
  return take(*size);
}

std::string McapCursor::string() {
  std::size_t n = 0;
  const std::uint8_t* p = bytes(&n);
  return std::string(reinterpret_cast<const char*>(p), n);
}

McapCursor McapCursor::block() {
  std::size_t n = 0;
  const std::uint64_t at = offset();
  const std::uint8_t* p = bytes(&n);
  return McapCursor(p, n, at + 4);
}

std::map<std::string, std::string> McapCursor::string_map() {
  McapCursor entries = block();
  std::map<std::string, std::string> out;
  while (entries.left() > 0) {
    std::string key = entries.string();
    out[key] = entries.string();
  }
  return out;
}

std::map<std::uint16_t, std::uint64_t> McapCursor::id_map() {
  McapCursor entries = block();
  std::map<std::uint16_t, std::uint64_t> out;
  while (entries.left() > 0) {
    const std::uint16_t key = entries.u16();
    out[key] = entries.u64();
  }
  return out;
}

void McapBytes::u16(std::uint16_t v) {
  u8(static_cast<std::uint8_t>(v)), u8(static_cast<std::uint8_t>(v >> 8));
}

void McapBytes::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}

void McapBytes::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}

void McapBytes::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size()));
  raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

void McapBytes::string_map(const std::map<std::string, std::string>& m) {
  McapBytes entries;
  for (const auto& [key, value] : m) entries.string(key), entries.string(value);
  u32(static_cast<std::uint32_t>(entries.size()));
  raw(entries.data());
}

void McapBytes::id_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  McapBytes entries;
  for (const auto& [key, value] : m) entries.u16(key), entries.u64(value);
  u32(static_cast<std::uint32_t>(entries.size()));
  raw(entries.data());
}

void McapBytes::record(McapOp op, const McapBytes& content) {
  u8(static_cast<std::uint8_t>(op));
  u64(content.size());
  raw(content.data());
}

std::vector<std::uint8_t> mcap_compress(const std::string& compression, const std::vector<std::uint8_t>& records) {
  if (compression.empty()) return records;
  std::vector<std::uint8_t> out;
  if (compression == "zstd") {
    out.resize(ZSTD_compressBound(records.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (compression == "lz4") {
    LZ4F_preferences_t preferences{};
    preferences.frameInfo.contentSize = records.size();
    out.resize(LZ4F_compressFrameBound(records.size(), &preferences));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), &preferences);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    throw std::invalid_argument("MCAP chunks are compressed with zstd or lz4, or not at all; not '" + compression + "'");
  }
  return out;
}

std::vector<std::uint8_t> mcap_decompress(const std::string& compression, const std::uint8_t* data, std::size_t size,
                                          std::uint64_t uncompressed_size, std::uint64_t offset) {
  if (uncompressed_size > kMostMcapChunkBytes) {
    throw McapError(offset, "a chunk of " + std::to_string(uncompressed_size) + " bytes uncompressed, over the " +
                                std::to_string(kMostMcapChunkBytes) + " driftlab reads");
  }
  if (compression.empty()) {
    if (size != uncompressed_size) {
      throw McapError(offset, "an uncompressed chunk of " + std::to_string(size) + " bytes says it holds " +
                                  std::to_string(uncompressed_size));
    }
    return std::vector<std::uint8_t>(data, data + size);
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(uncompressed_size));
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n)) throw McapError(offset, std::string("a zstd chunk does not decompress: ") + ZSTD_getErrorName(n));
    if (n != out.size()) {
      throw McapError(offset, "a zstd chunk decompresses to " + std::to_string(n) + " bytes, not the " + std::to_string(out.size()) +
                                  " it says");
    }
    return out;
  }
  if (compression == "lz4") {
    Lz4FrameDecoder decoder;
    const Lz4FrameDecoder::Result r = decoder.decode(data, size, out.data(), out.size(), true);
    if (!r.error.empty()) throw McapError(offset, "an lz4 chunk does not decompress: " + r.error);
    if (!r.finished || r.written != out.size()) {
      throw McapError(offset, "an lz4 chunk decompresses to " + std::to_string(r.written) + " bytes" +
                                  (!r.finished ? " and an unfinished frame" : "") + ", not the " + std::to_string(out.size()) +
                                  " it says");
    }
    return out;
  }
  throw McapError(offset, "a chunk compressed with '" + compression + "', which MCAP readers need not know (zstd, lz4 or none)");
}

}  // namespace driftlab
