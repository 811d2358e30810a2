// Runs a scenario headless in simulated time: a fixed-step lock-step loop of
// physics, encoders, controller and estimators, recording ground truth and
// every estimate at the record period and scoring each as it goes (RunRecorder).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimators/pose_estimator.h"
#include "sim/run_recorder.h"
#include "sim/run_result.h"
#include "sim/scenario.h"

namespace driftlab {

// The estimators a scenario asks for, starting from its start pose with the
// robot's nominal geometry.
std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const Scenario& scenario);

struct RunOptions {
  bool keep_wheel_setpoints = false;
  bool keep_encoder_readings = false;  // for `driftlab run --record`
  // What the result keeps of the records and sonar readings, and the run
  // folder they stream to (RunRecorder); by default all is kept, nothing streamed.
  RecordOptions recording;
};

// With the scenario's expect_memory, resident memory is sampled as it asks
// and judged (RunResult::memory, memory_check).
RunResult run_scenario(const Scenario& scenario, const RunOptions& options = {});

// A result with one empty estimate per estimator, named as they are.
RunResult start_run_result(const Scenario& scenario, const std::vector<std::unique_ptr<PoseEstimator>>& estimators);
// Appends what each estimator reports it did (EstimatorEvent) to the run's
// events, then puts all of them in time order (a stable sort).
void add_estimator_events(const std::vector<std::unique_ptr<PoseEstimator>>& estimators, RunResult* result);

}  // namespace driftlab
