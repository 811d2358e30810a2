// SPDX-License-Identifier: Apache-2.0
// One topic's serialized messages, gathered from a bag's chunks into one
// buffer and handed back in receive-time order, to be decoded one at a time:
// a long topic is held as its bytes (about 100 a JointState), never all
// decoded at once (decoded all at once, a 21-minute log's two topics cost,
// in page faults alone, half the time of its whole replay from text).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "sim/logs/bag_message_decode.h"

namespace driftlab {

class SerializedMessages {
 public:
  void reserve(std::size_t messages) { entries_.reserve(messages); }
  void add(std::int64_t receive_ns, MessageEncoding encoding, const void* data, std::size_t size);
  std::size_t size() const { return entries_.size(); }

  // Each message in receive-time order, those of equal time in the order
  // added (as a bag plays), with its 1-based place in that order.
  using Visitor = std::function<void(std::size_t index, std::int64_t receive_ns, MessageEncoding encoding, const std::uint8_t* data,
                                     std::size_t size)>;
  void for_each_in_time_order(const Visitor& visit) const;

 private:
  struct Entry {
    std::int64_t receive_ns = 0;
    const std::uint8_t* data = nullptr;  // in one of blocks_
    std::size_t size = 0;
    MessageEncoding encoding = MessageEncoding::kCdr;
  };
  std::vector<Entry> entries_;
  // Blocks that never move once filled: no copy of what came before as the topic grows.
  std::vector<std::unique_ptr<std::uint8_t[]>> blocks_;
  std::size_t block_size_ = 0, block_used_ = 0;  // of the last block
};

}  // namespace driftlab
