// SPDX-License-Identifier: Apache-2.0
// One sonar reading: which transducer fired, when, and the range it read.
#pragma once

namespace driftlab {

struct SonarReading {
  double t_s = 0.0;
  int transducer = 0;      // index into the robot's sonar ring
  double range_m = 0.0;    // the maximum range when no echo returned
  bool max_range = false;
};

}  // namespace driftlab
