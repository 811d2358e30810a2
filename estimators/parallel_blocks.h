// SPDX-License-Identifier: Apache-2.0
// A few threads that share out numbered blocks of work, for loops over a
// sample set whose iterations are independent (a filter's sensor update).
// The blocks are fixed by the caller, not by the thread count, and each
// block writes only its own results; the caller combines per-block partial
// sums in block order. So a result is bit-identical whether one thread runs
// every block or eight share them, in whatever order they finish.
//
// A run is a few hundred microseconds of work, so waking a sleeping thread
// (tens of microseconds or more on a virtual machine) would eat much of it:
// the workers, and the caller waiting for them, spin for a while (200 µs,
// yielding) before they sleep.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace driftlab {

class ParallelBlocks {
 public:
  // At most this many threads in all (the caller's included).
  static constexpr int kMostThreads = 64;
  // `threads` ≥ 1 (clamped to kMostThreads); 1 runs every block on the caller's thread.
  explicit ParallelBlocks(int threads);
  ~ParallelBlocks();
  ParallelBlocks(const ParallelBlocks&) = delete;
  ParallelBlocks& operator=(const ParallelBlocks&) = delete;

  // Calls work(b) once for each b in [0, blocks) (at most 2^32), on the
  // caller's thread and the workers', and returns when every call has returned.
  void run(std::size_t blocks, const std::function<void(std::size_t)>& work);

 private:
  void work_loop();
  // Claims and runs blocks of run number `generation` until none is left.
  void take_blocks(std::uint32_t generation, const std::function<void(std::size_t)>* job, std::size_t blocks);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  // The run's job and size, written before its number is published.
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t blocks_ = 0;
  std::atomic<std::uint32_t> generation_{0};  // one per run(), written under mutex_
  // The run's number (high 32 bits) and its next unclaimed block (low 32):
  // a worker that wakes late for a run already over finds another number
  // and claims nothing, so it never calls a job that has returned.
  std::atomic<std::uint64_t> claim_{0};
  std::atomic<std::size_t> blocks_done_{0};
  std::atomic<bool> stopping_{false};
};

}  // namespace driftlab
