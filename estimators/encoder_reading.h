// SPDX-License-Identifier: Apache-2.0
// One sample of a differential-drive robot's wheel encoders: what the robot's
// sensors report, and all that odometry-based estimators get to see (§1.3.2).
#pragma once

#include <cstdint>

namespace driftlab {

struct EncoderReading {
  double t_s = 0.0;             // simulated (or log) time of the sample
  std::int64_t left_ticks = 0;  // cumulative counts since power-on, forward positive
  std::int64_t right_ticks = 0;
};

}  // namespace driftlab
