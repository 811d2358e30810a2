// SPDX-License-Identifier: Apache-2.0
#include "estimators/parallel_blocks.h"

#include <algorithm>
#include <chrono>

namespace driftlab {

namespace {

constexpr std::chrono::microseconds kSpin{200};

// Polls `ready` for up to kSpin, yielding between polls; true once it holds.
template <typename Ready>
bool spin_until(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int polls = 0;; ++polls) {
    if (ready()) return true;
    if ((polls & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
}

}  // namespace

ParallelBlocks::ParallelBlocks(int threads) {
  const int count = std::clamp(threads, 1, kMostThreads);
  for (int t = 1; t < count; ++t) workers_.emplace_back([this] { work_loop(); });
}

ParallelBlocks::~ParallelBlocks() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true);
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
  if (blocks_done_.fetch_add(done, std::memory_order_acq_rel) + done == blocks) {
    std::lock_guard<std::mutex> lock(mutex_);  // so the caller cannot miss it between its check and its wait
    finished_.notify_one();
  }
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
    blocks_done_.store(0, std::memory_order_relaxed);
    generation = generation_.load(std::memory_order_relaxed) + 1;
    claim_.store(static_cast<std::uint64_t>(generation) << 32, std::memory_order_release);
    generation_.store(generation, std::memory_order_release);
  }
  wake_.notify_all();
  take_blocks(generation, &work, blocks);
  const auto all_done = [&] { return blocks_done_.load(std::memory_order_acquire) == blocks; };
  if (!spin_until(all_done)) {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, all_done);
  }
}

void ParallelBlocks::work_loop() {
  std::uint32_t seen = 0;
  for (;;) {
    const auto new_run = [&] {
      return stopping_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
    };
    if (!spin_until(new_run)) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, new_run);
    }
    if (stopping_.load(std::memory_order_acquire)) return;
    const std::function<void(std::size_t)>* job = nullptr;
    std::size_t blocks = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen = generation_.load(std::memory_order_relaxed);
      job = job_;
      blocks = blocks_;
    }
    take_blocks(seen, job, blocks);
  }
}

}  // namespace driftlab
