// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_worker_pool.h"

#include <poll.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/external/child_process.h"

namespace driftlab {

namespace {

int reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

SweepWorkerPool::SweepWorkerPool(std::size_t capacity, ForkHooks hooks)
    : capacity_(std::max<std::size_t>(1, capacity)), hooks_(std::move(hooks)), slot_taken_(capacity_, false) {
  static_assert(std::atomic<double>::is_always_lock_free, "a slot must work across processes");
  void* shared = ::mmap(nullptr, capacity_ * sizeof(std::atomic<double>), PROT_READ | PROT_WRITE,
                        MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error(std::string("cannot share memory with the workers: ") + std::strerror(errno));
  slots_ = static_cast<std::atomic<double>*>(shared);
  for (std::size_t i = 0; i < capacity_; ++i) new (&slots_[i]) std::atomic<double>(0.0);
  for (std::size_t i = 0; i < capacity_; ++i) watches_.push_back(make_shared_call_watch());
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous_sigpipe_);
}

SweepWorkerPool::~SweepWorkerPool() {
  // Workers still here when the pool goes (a throw in the coordinator) are
  // mid-run or waiting for one: neither is wanted any more.
  for (const Worker& w : workers_) ::kill(w.pid, SIGKILL);
  while (!workers_.empty()) retire(workers_.size() - 1);
  ::munmap(slots_, capacity_ * sizeof(std::atomic<double>));
  for (EstimatorCallWatch* watch : watches_) release_call_watch(watch);
  ::sigaction(SIGPIPE, &previous_sigpipe_, nullptr);
}

void SweepWorkerPool::start(const Work& work) {
  const auto free_slot = std::find(slot_taken_.begin(), slot_taken_.end(), false);
  if (free_slot == slot_taken_.end()) throw std::logic_error("SweepWorkerPool: every slot is taken");
  const std::size_t slot = static_cast<std::size_t>(free_slot - slot_taken_.begin());
  int down[2], up[2];
  if (::pipe(down) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  if (::pipe(up) != 0) {
    const int error = errno;
    ::close(down[0]), ::close(down[1]);
    throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(error));
  }
  clear_call_watch(watches_[slot]);  // the slot's last worker may have died inside a call
  std::fflush(nullptr);  // the child must not write the parent's buffered output again
  const pid_t parent = ::getpid();
  if (hooks_.before) hooks_.before();
  const pid_t pid = ::fork();
  const int fork_error = errno;
  if (pid != 0 && hooks_.in_parent) hooks_.in_parent();
  if (pid < 0) {
    const int error = fork_error;
    for (const int fd : {down[0], down[1], up[0], up[1]}) ::close(fd);
    throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(error));
  }
  if (pid == 0) {
    if (hooks_.in_child) hooks_.in_child();
    // A worker dies with its coordinator, mid-run or not: nothing is left
    // computing (or holding the sweep folder's lock) for a sweep that is gone.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(3);
    ::close(down[1]);
    ::close(up[0]);
    for (const Worker& w : workers_) {  // the other workers' pipes are not this one's
      ::close(w.to_worker);
      ::close(w.from_worker);
    }
    // Its estimators' calls are watched by the coordinator, and what their
    // programs leave behind is this worker's to kill after each run.
    set_call_watch(watches_[slot]);
    become_subreaper();
    std::size_t run = 0;
    int status = 0;
    while (::read(down[0], &run, sizeof run) == static_cast<ssize_t>(sizeof run)) {
      try {
        work(run, &slots_[slot]);
      } catch (...) {
        status = 3;  // no record: the coordinator records the error
        break;
      }
      kill_stray_children();
      if (::write(up[1], &run, sizeof run) != static_cast<ssize_t>(sizeof run)) break;
    }
    std::fflush(nullptr);
    ::_exit(status);
  }
  ::close(down[0]);
  ::close(up[1]);
  slot_taken_[slot] = true;
  Worker w;
  w.pid = pid;
  w.to_worker = down[1];
  w.from_worker = up[0];
  w.slot = slot;
  workers_.push_back(w);
}

void SweepWorkerPool::assign(std::size_t index, std::size_t run) {
  Worker& w = workers_.at(index);
  w.run = run;
  slots_[w.slot].store(0.0, std::memory_order_relaxed);
  (void)!::write(w.to_worker, &w.run, sizeof w.run);
}

const EstimatorCallWatch& SweepWorkerPool::watch(std::size_t index) const { return *watches_[workers_.at(index).slot]; }

void SweepWorkerPool::stop(std::size_t index) { ::kill(workers_.at(index).pid, SIGKILL); }

double SweepWorkerPool::sim_time_s(std::size_t index) const {
  return slots_[workers_.at(index).slot].load(std::memory_order_relaxed);
}

std::vector<std::size_t> SweepWorkerPool::wait(int timeout_ms) {
  std::vector<pollfd> fds;
  for (const Worker& w : workers_) fds.push_back({w.from_worker, POLLIN, 0});
  std::vector<std::size_t> ready;
  const int count = ::poll(fds.data(), fds.size(), timeout_ms);
  if (count < 0) {
    if (errno == EINTR) return ready;
    throw std::runtime_error(std::string("waiting for the worker processes: ") + std::strerror(errno));
  }
  for (std::size_t i = fds.size(); i-- > 0;) {
    if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) ready.push_back(i);
  }
  return ready;
}

bool SweepWorkerPool::answered(std::size_t index) {
  const Worker& w = workers_.at(index);
  std::size_t done = 0;
  return ::read(w.from_worker, &done, sizeof done) == static_cast<ssize_t>(sizeof done) && done == w.run;
}

int SweepWorkerPool::retire(std::size_t index) {
  const Worker w = workers_.at(index);
  ::close(w.to_worker);
  ::close(w.from_worker);
  const int status = reap(w.pid);
  slot_taken_[w.slot] = false;
  workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(index));
  return status;
}

}  // namespace driftlab
