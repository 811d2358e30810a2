// SPDX-License-Identifier: Apache-2.0
// A run's messages (run_bag_messages.h) as a ROS 1 bag, its chunks LZ4
// compressed, through Debian's rosbag_storage.
#pragma once

#include <string>

#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// Writes the bag at `path` (a temporary of run_bag.h's); throws std::runtime_error when it cannot.
void write_ros1_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result);

}  // namespace driftlab
