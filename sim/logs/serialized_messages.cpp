// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/serialized_messages.h"

#include <algorithm>
#include <cstring>

namespace driftlab {

namespace {

constexpr std::size_t kBlockBytes = 4u << 20;

}  // namespace

void SerializedMessages::add(std::int64_t receive_ns, MessageEncoding encoding, const void* data, std::size_t size) {
  if (blocks_.empty() || size > block_size_ - block_used_) {
    block_size_ = std::max(kBlockBytes, size);
    blocks_.emplace_back(new std::uint8_t[block_size_]);  // left unset: every byte used is written
    block_used_ = 0;
  }
  std::uint8_t* at = blocks_.back().get() + block_used_;
  if (size > 0) std::memcpy(at, data, size);
  block_used_ += size;
  entries_.push_back({receive_ns, at, size, encoding});
}

void SerializedMessages::for_each_in_time_order(const Visitor& visit) const {
  std::vector<std::size_t> order(entries_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto earlier = [&](std::size_t a, std::size_t b) { return entries_[a].receive_ns < entries_[b].receive_ns; };
  if (!std::is_sorted(order.begin(), order.end(), earlier)) std::stable_sort(order.begin(), order.end(), earlier);
  std::size_t index = 0;
  for (const std::size_t i : order) {
    const Entry& e = entries_[i];
    visit(++index, e.receive_ns, e.encoding, e.data, e.size);
  }
}

}  // namespace driftlab
