// SPDX-License-Identifier: Apache-2.0
// The measurements of the notes' calibration (§1.4.6): one "encoder measured"
// pair a line (what odometry said, what was measured: metres for a run, radians
// for a turn), '#' starting a comment, blank lines skipped.
#pragma once

#include <string>
#include <vector>

#include "estimators/calibration.h"

namespace driftlab {

// At least two pairs, each finite with a nonzero encoder value; throws
// ConfigError naming the file and line.
std::vector<CalibrationPair> read_calibration_pairs(const std::string& path);

}  // namespace driftlab
