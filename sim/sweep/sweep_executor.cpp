// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_executor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim/session/expectations.h"
#include "sim/run/scenario_runner.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> estimator_names(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& e : scenario.estimators) names.push_back(e.name);
  return names;
}

fs::path record_path(const std::string& dir, std::size_t run) {
  return fs::path(dir) / (std::to_string(run) + ".csv");
}

// "# wall_time_s 0.25" then the row.
void write_record(const std::string& dir, const SweepPlan& plan, const RunRecord& record) {
  const fs::path path = record_path(dir, record.run.index);
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    char line[64];
    std::snprintf(line, sizeof line, "# wall_time_s %.6f\n", record.wall_time_s);
    out << line << sweep_csv_row(plan, record) << "\n";
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write file");
  }
  fs::rename(temporary, path);
}

// The record of a finished run, or false when there is none (yet).
bool read_record(const std::string& dir, const SweepPlan& plan, const std::vector<std::string>& names,
                 std::size_t run, RunRecord* record) {
  const fs::path path = record_path(dir, run);
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string first, row;
  if (!std::getline(in, first) || !std::getline(in, row)) return false;
  double wall = 0.0;
  if (std::sscanf(first.c_str(), "# wall_time_s %lf", &wall) != 1) return false;
  *record = parse_sweep_csv_row(plan, names, row, path.string(), 2);
  record->wall_time_s = wall;
  return record->run.index == run;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RunRecord run_sweep_run(const SweepRun& run, Scenario scenario, std::atomic<double>* sim_time_s) {
  const auto start = std::chrono::steady_clock::now();
  scenario.seed = run.seed;
  scenario.snapshots.clear();  // a sweep scores; `driftlab run --seed` shows
  // The sweep spreads its runs over the cores; a filter's own threads would
  // only contend with them (and change nothing in the results).
  for (EstimatorConfig& estimator : scenario.estimators) {
    if (estimator.type->use_one_thread) estimator.type->use_one_thread(&estimator);
  }
  RunRecord record;
  try {
    RunOptions options;
    options.recording.keep_last = 1;  // a row needs the scores, not the trajectories
    options.progress_sim_time_s = sim_time_s;
    const RunResult result = run_scenario(scenario, options);
    record = make_run_record(run, result, check_expectations(scenario.expectations, result));
  } catch (const std::bad_alloc&) {
    record = error_record(run, "out of memory");
  } catch (const std::exception& e) {
    record = error_record(run, e.what());
  }
  record.wall_time_s = seconds_since(start);
  return record;
}

SweepExecution execute_sweep(const SweepPlan& plan, const std::vector<Scenario>& combinations,
                             const SweepExecutionOptions& options) {
  if (combinations.size() != plan.combination_count() || combinations.empty()) {
    throw std::invalid_argument("execute_sweep: one scenario per combination is needed");
  }
  if (options.workers < 1) throw std::invalid_argument("execute_sweep: workers must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> names = estimator_names(combinations.front());
  SweepExecution execution;
  SweepProgress progress;
  std::map<std::size_t, RunRecord> finished;
  std::vector<std::size_t> pending;
  for (std::size_t run = 0; run < plan.run_count(); ++run) {
    if (!plan.in_shard(run)) continue;
    ++progress.total;
    RunRecord record;
    // A run that ended in an error is run again: the cause may have been the machine.
    if (read_record(options.records_dir, plan, names, run, &record) && record.status.rfind("error", 0) != 0) {
      progress.missed += !record.passed;
      finished.emplace(run, record);
    } else {
      pending.push_back(run);
    }
  }
  execution.resumed = progress.resumed = progress.done = finished.size();
  if (options.on_progress) options.on_progress(progress);

  // One slot a worker in memory shared with the workers: the simulated time
  // its run has reached, for the progress of the runs in flight.
  static_assert(std::atomic<double>::is_always_lock_free, "a slot must work across processes");
  const std::size_t slots = static_cast<std::size_t>(options.workers);
  const std::size_t shared_bytes = slots * sizeof(std::atomic<double>);
  void* shared = ::mmap(nullptr, shared_bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error(std::string("cannot share memory with the workers: ") + std::strerror(errno));
  const std::unique_ptr<void, std::function<void(void*)>> unmap(shared, [shared_bytes](void* p) { ::munmap(p, shared_bytes); });
  auto* sim_time_s = static_cast<std::atomic<double>*>(shared);
  for (std::size_t i = 0; i < slots; ++i) new (&sim_time_s[i]) std::atomic<double>(0.0);
  std::vector<bool> slot_taken(slots, false);

  // A pool of long-lived workers: each reads run numbers from its pipe, makes
  // the run, writes its record and answers with the number. One fork serves
  // many runs; a worker that dies costs its run and is replaced.
  struct Worker {
    pid_t pid = -1;
    int to_worker = -1;
    int from_worker = -1;
    std::size_t run = 0;
    std::size_t slot = 0;
  };
  std::vector<Worker> workers;
  std::size_t next = 0;
  const auto start_worker = [&]() {
    const std::size_t slot = static_cast<std::size_t>(std::find(slot_taken.begin(), slot_taken.end(), false) - slot_taken.begin());
    slot_taken.at(slot) = true;
    int down[2], up[2];
    if (::pipe(down) != 0 || ::pipe(up) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // the child must not write the parent's buffered output again
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    if (pid == 0) {
      // A worker dies with its coordinator, mid-run or not: nothing is left
      // computing (or holding the sweep folder's lock) for a sweep that is gone.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(3);
      ::close(down[1]);
      ::close(up[0]);
      for (const Worker& w : workers) {  // the other workers' pipes are not this one's
        ::close(w.to_worker);
        ::close(w.from_worker);
      }
      std::size_t run = 0;
      int status = 0;
      while (::read(down[0], &run, sizeof run) == static_cast<ssize_t>(sizeof run)) {
        const SweepRun sweep_run = plan.run(run);
        try {
          const Scenario& scenario = combinations[sweep_run.combination];
          write_record(options.records_dir, plan,
                       options.run_one ? options.run_one(sweep_run, scenario, &sim_time_s[slot])
                                       : run_sweep_run(sweep_run, scenario, &sim_time_s[slot]));
        } catch (...) {
          status = 3;  // no record: the coordinator records the error
          break;
        }
        if (::write(up[1], &run, sizeof run) != static_cast<ssize_t>(sizeof run)) break;
      }
      std::fflush(nullptr);
      ::_exit(status);
    }
    ::close(down[0]);
    ::close(up[1]);
    Worker w;
    w.pid = pid;
    w.to_worker = down[1];
    w.from_worker = up[0];
    w.slot = slot;
    workers.push_back(w);
  };
  const auto assign = [&](Worker& w) {
    w.run = pending[next++];
    sim_time_s[w.slot].store(0.0, std::memory_order_relaxed);
    // A worker that died meanwhile fails this write (EPIPE, SIGPIPE being
    // ignored); its closed pipe then shows in poll and the run is recorded.
    (void)!::write(w.to_worker, &w.run, sizeof w.run);
  };
  const auto report = [&]() {
    progress.elapsed_s = seconds_since(start);
    progress.in_flight = workers.size();
    progress.in_flight_share = 0.0;
    for (const Worker& w : workers) {
      const double duration_s = combinations[plan.run(w.run).combination].duration_s;
      const double reached_s = sim_time_s[w.slot].load(std::memory_order_relaxed);
      progress.in_flight_share += std::clamp(reached_s / duration_s, 0.0, 1.0);
    }
    if (options.on_progress) options.on_progress(progress);
  };
  const auto finish_run = [&](std::size_t run, RunRecord record) {
    (record.status.rfind("error", 0) == 0 ? progress.errors : progress.missed) += !record.passed;
    ++progress.done;
    execution.runs_wall_time_s += record.wall_time_s;
    finished.emplace(run, std::move(record));
  };
  const auto retire = [&](std::size_t index) {  // closes a worker's pipes and reaps it
    Worker& w = workers[index];
    ::close(w.to_worker);
    ::close(w.from_worker);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    slot_taken[w.slot] = false;
    workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(index));
    return status;
  };
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  const std::size_t pool = std::min<std::size_t>(static_cast<std::size_t>(options.workers), pending.size());
  for (std::size_t i = 0; i < pool; ++i) start_worker();
  for (Worker& w : workers) assign(w);
  const int interval_ms = std::max(1, static_cast<int>(std::lround(1000.0 * options.progress_interval_s)));
  auto last_report = std::chrono::steady_clock::now();
  while (!workers.empty()) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.from_worker, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), interval_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for the worker processes: ") + std::strerror(errno));
    }
    if (ready == 0 || seconds_since(last_report) >= options.progress_interval_s) {
      report();  // runs in flight: the bar moves between finished runs too
      last_report = std::chrono::steady_clock::now();
      if (ready == 0) continue;
    }
    for (std::size_t i = fds.size(); i-- > 0;) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = workers[i];
      std::size_t done = 0;
      const ssize_t got = ::read(w.from_worker, &done, sizeof done);
      RunRecord record;
      if (got == static_cast<ssize_t>(sizeof done) && done == w.run &&
          read_record(options.records_dir, plan, names, w.run, &record)) {
        finish_run(w.run, std::move(record));
        if (next < pending.size()) {
          assign(w);
        } else {
          retire(i);  // EOF on its pipe: the worker exits
        }
        report();
        last_report = std::chrono::steady_clock::now();
        continue;
      }
      // The worker died (or broke its protocol) during its run.
      const std::size_t run = w.run;
      const int status = retire(i);
      const std::string why = WIFSIGNALED(status)
                                  ? std::string("the worker died of signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                        strsignal(WTERMSIG(status)) + ")"
                                  : "the worker exited with status " + std::to_string(WEXITSTATUS(status)) + " and no record";
      record = error_record(plan.run(run), why);
      write_record(options.records_dir, plan, record);
      finish_run(run, std::move(record));
      if (next < pending.size()) {
        start_worker();
        assign(workers.back());
      }
      report();
      last_report = std::chrono::steady_clock::now();
    }
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
  for (auto& [run, record] : finished) {
    execution.records.push_back(std::move(record));
  }
  execution.wall_time_s = seconds_since(start);
  return execution;
}

}  // namespace driftlab
