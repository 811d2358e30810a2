// SPDX-License-Identifier: Apache-2.0
// Runs a sweep's runs on a pool of worker processes (sweep_worker_pool.h),
// forked from the coordinator: a worker is sent run after run, makes each
// with its scenario and seed, writes its record (a sweep.csv row) to the
// records folder under a temporary name and renames it into place. A worker
// that crashes costs only its run, which is recorded as an error, and is
// replaced. Processes, not threads: each worker has its own copy of the
// process (Bullet's global callbacks, allocators), so runs cannot disturb
// each other and the outputs do not depend on scheduling.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sim/config/available_cores.h"
#include "sim/run/scenario.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"
#include "sim/sweep/sweep_worker_pool.h"

namespace driftlab {

struct SweepProgress {
  std::size_t done = 0;    // runs finished, resumed ones included
  std::size_t total = 0;   // runs of this shard
  std::size_t missed = 0;  // finished runs that missed an expect: threshold (or whose robot tipped)
  std::size_t errors = 0;  // runs that ended in an error: no result
  double elapsed_s = 0.0;  // wall time since this execution started
  std::size_t resumed = 0;
  std::size_t in_flight = 0;      // runs being made now
  double in_flight_share = 0.0;   // of those, the share of their simulated time done, summed (0 to in_flight)
};

struct SweepExecution {
  std::vector<RunRecord> records;  // this shard's runs, in run order
  std::size_t resumed = 0;         // records found in the folder and not run again
  double wall_time_s = 0.0;        // of the whole execution
  double runs_wall_time_s = 0.0;   // the runs' own wall time, summed (measured in the workers)
};

using SweepResultKeeper = std::function<void(const SweepRun& run, const Scenario& scenario, const RunResult& result)>;

struct SweepExecutionOptions {
  int workers = 1;
  std::string records_dir;  // must exist; records already there are kept (--resume)
  // After every finished run, and every progress_interval_s while runs are
  // in flight (with their simulated-time progress), from the start.
  std::function<void(const SweepProgress&)> on_progress;
  double progress_interval_s = 0.25;
  // What a worker does with a run, given its slot of simulated time; empty:
  // run_sweep_run (tests put crashes and held runs here).
  std::function<RunRecord(const SweepRun&, const Scenario&, std::atomic<double>* sim_time_s)> run_one;
  // When set, each run keeps every record and encoder reading, and the worker
  // gives its whole result to this (`--bag` writes the run's bag) before
  // recording it; what it throws makes the run an error.
  SweepResultKeeper keep_result;
  ForkHooks fork_hooks;  // around each worker's fork (sweep_worker_pool.h)
};

// `combinations[c]` is the plan's combination c, loaded and validated. Runs
// take their combination's scenario with the run's seed and no snapshots.
SweepExecution execute_sweep(const SweepPlan& plan, const std::vector<Scenario>& combinations,
                             const SweepExecutionOptions& options);

// One run in this process: what a worker does (also used by tests). When
// given, `sim_time_s` is kept at the simulated time the run has reached (a
// worker's slot in memory its coordinator reads).
RunRecord run_sweep_run(const SweepRun& run, Scenario scenario, std::atomic<double>* sim_time_s = nullptr,
                        const SweepResultKeeper& keep_result = {});

}  // namespace driftlab
