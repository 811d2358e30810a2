// SPDX-License-Identifier: Apache-2.0
// The sweep's long-lived worker processes, owned: each reads run numbers
// from its pipe, does the run (the work given to start(), which writes the
// run's record), and answers with the number. One fork serves many runs; a
// worker that dies costs its run and can be replaced.
//
// The pool holds what the coordinator changes for its workers and gives it
// all back on every path out, a throw included: while it lives SIGPIPE is
// ignored (a write to a dead worker fails instead of killing the
// coordinator); when it goes, every worker still running is killed and
// reaped, their pipes closed, the shared memory unmapped and the old SIGPIPE
// handler put back.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "sim/external/estimator_call_watch.h"

namespace driftlab {

// What a process holding more than driftlab's C++ must do around each fork
// of a worker (the Python module: its interpreter's lock and state, as
// os.fork does); each may be empty.
struct ForkHooks {
  std::function<void()> before;     // in the coordinator, just before fork()
  std::function<void()> in_parent;  // in the coordinator, just after (a failed fork too)
  std::function<void()> in_child;   // first thing in the worker
};

class SweepWorkerPool {
 public:
  // What a worker does with one run: make it and write its record; `sim_time_s`
  // is its slot, kept at the simulated time the run has reached. A throw ends
  // the worker with no record (exit status 3).
  using Work = std::function<void(std::size_t run, std::atomic<double>* sim_time_s)>;

  // Room for `capacity` workers at once (≥ 1), each with a slot of memory
  // shared with the coordinator. Throws std::runtime_error when the memory
  // cannot be had.
  explicit SweepWorkerPool(std::size_t capacity, ForkHooks hooks = {});
  ~SweepWorkerPool();
  SweepWorkerPool(const SweepWorkerPool&) = delete;
  SweepWorkerPool& operator=(const SweepWorkerPool&) = delete;

  // Forks a worker (into the first free slot) that does `work` for every run it is sent.
  void start(const Work& work);
  std::size_t size() const { return workers_.size(); }
  // Sends worker `index` a run. A worker that died meanwhile fails this write
  // (EPIPE); its closed pipe then shows in wait().
  void assign(std::size_t index, std::size_t run);
  // The run worker `index` has in hand, and the simulated time it has reached.
  std::size_t run_of(std::size_t index) const { return workers_[index].run; }
  double sim_time_s(std::size_t index) const;
  // Waits up to `timeout_ms` for workers with an answer (or a closed pipe);
  // their indices, highest first (so retiring one leaves the others' indices
  // as they were). Empty on a timeout or a signal.
  std::vector<std::size_t> wait(int timeout_ms);
  // What estimator call worker `index` has in flight (EstimatorCallWatch).
  const EstimatorCallWatch& watch(std::size_t index) const;
  // Kills worker `index` (a call of its ran past its limit); its closed pipe then shows in wait().
  void stop(std::size_t index);
  // Reads worker `index`'s answer: true when it is the number of its run.
  bool answered(std::size_t index);
  // Closes the worker's pipes (it exits at their end, or has died), reaps it
  // and frees its slot; its wait status.
  int retire(std::size_t index);

 private:
  struct Worker {
    pid_t pid = -1;
    int to_worker = -1;
    int from_worker = -1;
    std::size_t run = 0;
    std::size_t slot = 0;
  };
  std::size_t capacity_;
  ForkHooks hooks_;
  std::atomic<double>* slots_ = nullptr;  // shared with the workers (mmap)
  std::vector<EstimatorCallWatch*> watches_;  // a slot each, shared too
  std::vector<bool> slot_taken_;
  std::vector<Worker> workers_;
  struct sigaction previous_sigpipe_ {};
};

}  // namespace driftlab
