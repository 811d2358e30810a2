// SPDX-License-Identifier: Apache-2.0
// A log of laser scans, one a line: t_s, then each beam's range (m), then,
// optionally, each beam's kind (a LaserReturnKind: 0 hit, 1 short, 2 max
// range, 3 random; for the trajectory hash): the columns `driftlab run
// --record` writes to log/laser.txt, as many beams as the robot's laser has.
#pragma once

#include <string>
#include <vector>

#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// The scans in stamp order (a stable sort); where the scanner was is
// unknown (X_map_laser NaN). Throws ConfigError naming the file, line and column.
std::vector<LaserScanRecord> read_laser_log(const std::string& path, const EstimationSetup& setup);

}  // namespace driftlab
