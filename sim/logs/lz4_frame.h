// SPDX-License-Identifier: Apache-2.0
// An LZ4 frame (liblz4's frame format, which roslz4 writes too: a ROS 1
// bag's chunks, an MCAP file's lz4 chunks) decompressed into a buffer of the
// size its container says, through one liblz4 context kept from frame to
// frame: a fresh context allocates its own block buffer, whose page faults
// cost more than the decompression of a 768 KB chunk.
#pragma once

#include <cstddef>
#include <string>

struct LZ4F_dctx_s;  // lz4frame.h's LZ4F_dctx

namespace driftlab {

class Lz4FrameDecoder {
 public:
  Lz4FrameDecoder() = default;
  ~Lz4FrameDecoder();
  Lz4FrameDecoder(const Lz4FrameDecoder&) = delete;
  Lz4FrameDecoder& operator=(const Lz4FrameDecoder&) = delete;

  struct Result {
    std::size_t written = 0;  // bytes of `out`
    bool finished = false;    // the frame ended (its end mark and checksum read)
    std::string error;        // liblz4's name for what went wrong, empty when nothing did
  };
  // `verify`: check the frame's content checksum (a caller that checked it once may skip it).
  Result decode(const void* in, std::size_t in_size, void* out, std::size_t out_size, bool verify);

 private:
  LZ4F_dctx_s* context_ = nullptr;  // made at the first frame
};

}  // namespace driftlab
