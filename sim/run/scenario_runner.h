// SPDX-License-Identifier: Apache-2.0
// Runs a scenario headless in simulated time: a fixed-step lock-step loop of
// physics, encoders, sonar ring, controller and command script, whose
// readings and truth feed the run's estimation session (which records,
// scores, hashes and streams every estimate at the record period).
#pragma once

#include <atomic>
#include <vector>

#include "estimators/encoder_reading.h"
#include "sim/physics/drive_controller.h"
#include "sim/run/scenario.h"
#include "sim/session/estimation_session.h"
#include "sim/session/run_result.h"

namespace driftlab {

struct RunOptions {
  // The motor setpoints of every control update, when given (the bench
  // replays them through a bare physics loop).
  std::vector<WheelSpeedSetpoints>* wheel_setpoints = nullptr;
  bool keep_encoder_readings = false;  // for `driftlab run --record`
  // What the result keeps of the records and sonar readings, and the run
  // folder they stream to; by default all is kept, nothing streamed. Without
  // a SnapshotTaker, the scenario's snapshots are drawn off screen.
  RecordOptions recording;
  // When given, the simulated time reached, stored at every record: another
  // process (a sweep's coordinator) reads it from shared memory for its
  // progress bar. Lock-free, so safe across processes.
  std::atomic<double>* progress_sim_time_s = nullptr;
};

// With the scenario's expect_memory, resident memory is sampled as it asks
// and judged (RunResult::memory, memory_check).
RunResult run_scenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace driftlab
