// SPDX-License-Identifier: Apache-2.0
// Where each run of UMBmark's square test stopped, as measured on
// the floor: one "cw X Y" or "ccw X Y" line a run (metres, the stop in the
// run's start frame), '#' starting a comment, blank lines skipped.
#pragma once

#include <string>
#include <vector>

#include "estimators/umbmark.h"

namespace driftlab {

// Throws ConfigError naming the file and line.
std::vector<SquareRunEnd> read_square_stops(const std::string& path);

}  // namespace driftlab
