// SPDX-License-Identifier: Apache-2.0
// UMBmark in the simulator (estimators/umbmark.h): a scenario's robot drives
// an L × L square by its own odometry, `runs` times each way, each run a fresh
// robot with its own seed; the truth says where each run stopped. Then the
// test again with the odometry corrected as the result says, to show what the
// calibration bought. Counter-clockwise squares start at the scenario's start
// pose; clockwise ones L to its left, so both cover the same ground.
#pragma once

#include <vector>

#include "estimators/umbmark.h"
#include "sim/run/scenario.h"

namespace driftlab {

struct UmbmarkSettings {
  double side_m = 4.0;
  int runs = 5;  // each way
};

struct UmbmarkSession {
  std::vector<SquareRunEnd> stops;  // clockwise then counter-clockwise, in seed order
  UmbmarkResult result;
};

struct UmbmarkOutcome {
  UmbmarkSession before;
  UmbmarkSession after;  // with before.result's correction applied to the odometry
  double improvement = 0.0;  // before E_max,syst over after's
};

// The square runs of one session (seeds scenario.seed, +1, ...). Throws
// std::runtime_error when a robot tips over.
UmbmarkSession run_umbmark_session(const Scenario& scenario, const UmbmarkSettings& settings);

// A session, the correction, and a session with it.
UmbmarkOutcome run_umbmark(const Scenario& scenario, const UmbmarkSettings& settings);

}  // namespace driftlab
