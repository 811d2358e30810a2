// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/lz4_frame.h"

#include <lz4frame.h>

#include <new>

namespace driftlab {

Lz4FrameDecoder::~Lz4FrameDecoder() {
  if (context_) LZ4F_freeDecompressionContext(context_);
}

Lz4FrameDecoder::Result Lz4FrameDecoder::decode(const void* in, std::size_t in_size, void* out, std::size_t out_size, bool verify) {
  if (!context_ && LZ4F_isError(LZ4F_createDecompressionContext(&context_, LZ4F_VERSION))) throw std::bad_alloc();
  LZ4F_resetDecompressionContext(context_);
  LZ4F_decompressOptions_t options{};
  options.skipChecksums = verify ? 0 : 1;
  const auto* from = static_cast<const char*>(in);
  auto* to = static_cast<char*>(out);
  Result result;
  std::size_t read = 0, hint = 1;
  while (hint != 0 && read < in_size) {
    std::size_t out_room = out_size - result.written, in_left = in_size - read;
    hint = LZ4F_decompress(context_, to + result.written, &out_room, from + read, &in_left, &options);
    if (LZ4F_isError(hint)) {
      result.error = LZ4F_getErrorName(hint);
      return result;
    }
    result.written += out_room, read += in_left;
    if (out_room == 0 && in_left == 0) break;  // no progress: the output is full, or the input ended
  }
  result.finished = hint == 0;
  return result;
}

}  // namespace driftlab
