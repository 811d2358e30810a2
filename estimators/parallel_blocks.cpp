// SPDX-License-Identifier: Apache-2.0
#include "estimators/parallel_blocks.h"

#include <algorithm>

namespace driftlab {

ParallelBlocks::ParallelBlocks(int threads) {
  const int count = std::clamp(threads, 1, kMostThreads);
  for (int t = 1; t < count; ++t) workers_.emplace_back([this] { work_loop(); });
}

ParallelBlocks::~ParallelBlocks() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ParallelBlocks::take_blocks(std::uint32_t generation, const std::function<void(std::size_t)>* job,
                                 std::size_t blocks) {
  std::size_t done = 0;
  for (;;) {
    std::uint64_t claim = claim_.load(std::memory_order_acquire);
    const std::size_t block = static_cast<std::size_t>(claim & 0xFFFFFFFFu);
    if (static_cast<std::uint32_t>(claim >> 32) != generation || block >= blocks) break;
    if (!claim_.compare_exchange_weak(claim, claim + 1, std::memory_order_acq_rel)) continue;
    (*job)(block);
    ++done;
  }
  if (done == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  blocks_done_ += done;
  if (blocks_done_ == blocks_) finished_.notify_one();
}

void ParallelBlocks::run(std::size_t blocks, const std::function<void(std::size_t)>& work) {
  if (workers_.empty() || blocks < 2) {
    for (std::size_t b = 0; b < blocks; ++b) work(b);
    return;
  }
  std::uint32_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &work;
    blocks_ = blocks;
    blocks_done_ = 0;
    generation = ++generation_;
    claim_.store(static_cast<std::uint64_t>(generation) << 32, std::memory_order_release);
  }
  wake_.notify_all();
  take_blocks(generation, &work, blocks);
  std::unique_lock<std::mutex> lock(mutex_);
  finished_.wait(lock, [&] { return blocks_done_ == blocks_; });
  job_ = nullptr;
}

void ParallelBlocks::work_loop() {
  std::uint32_t seen = 0;
  for (;;) {
    const std::function<void(std::size_t)>* job = nullptr;
    std::size_t blocks = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      job = job_;
      blocks = blocks_;
    }
    if (job) take_blocks(seen, job, blocks);
  }
}

}  // namespace driftlab
