// SPDX-License-Identifier: Apache-2.0
// What a simulated run will cost, estimated from its scenario before it
// starts: the simulated time and physics steps, the bytes of its run folder
// and the memory it holds at once. A setting that would run for days, fill a
// disk or exhaust memory is refused with its estimate before any work starts
// (`--allow-large` runs it anyway), rather than discovered hours in.
//
// The estimates are upper bounds of the right order, not predictions: each
// per-item size is the largest driftlab writes or holds for that item (see
// run_cost.cpp), and a plugin's or program's own memory is not known here.
#pragma once

#include <string>

#include "sim/run/scenario.h"

namespace driftlab {

struct RunCost {
  double simulated_s = 0.0;
  double physics_steps = 0.0;
  double folder_bytes = 0.0;  // trajectories, covariances, sonar readings, snapshots (and the log with --record)
  double memory_bytes = 0.0;  // sample sets, the filter's map tables, snapshot frames, a recorded run's readings
  std::string folder_driver;  // what most of the folder is: "7 estimators' records every 0.1 s over 604800 s"
  std::string memory_driver;  // what most of the memory is
  double sweep_record_bytes = 0.0;  // what a sweep keeps of the run: its row and its record
};

// The limits beyond which `driftlab run` and `driftlab sweep` ask for --allow-large.
struct CostLimits {
  double simulated_s = 86400.0;    // a day of simulated time a run (the soak scenario's)
  double physics_steps = 2e7;      // a day at the default 5 ms step
  double folder_bytes = 4e9;       // written, by a run or by a sweep in all
  double memory_bytes = 8e9;       // held at once: by a run, or by a sweep's workers together
  double sweep_simulated_s = 2592000.0;  // 30 days of simulated time a sweep
};

// `record`: the run keeps every reading for its log (driftlab run --record).
RunCost estimate_run_cost(const Scenario& scenario, bool record);

// Empty when `cost` is within `limits`, else one line saying what is over and
// by how much: "would write about 6.1 GB (7 estimators' records every 0.1 s
// over 604800 s); the limit is 4 GB".
std::string run_cost_excess(const RunCost& cost, const CostLimits& limits = {});

// The same for a sweep of `runs` runs of this cost on `workers` processes at
// once: each run's simulated time, the simulated time in all, the workers'
// memory together and the records the sweep writes (its runs write no folders).
std::string sweep_cost_excess(const RunCost& per_run, double runs, int workers, const CostLimits& limits = {});

}  // namespace driftlab
