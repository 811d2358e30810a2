// SPDX-License-Identifier: Apache-2.0
// A run's messages (run_bag_messages.h) as a ROS 2 bag that `ros2 bag play`
// plays into a node: CDR (ros2_message_encode.h) in an MCAP file (the ros2
// profile, zstd chunks, a summary), or a rosbag2 folder of SQLite storage
// (<name>_0.db3 and metadata.yaml). /map_outline, a MarkerArray, is left
// out: a ROS 2 Marker's fields differ between distributions.
#pragma once

#include <string>

#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// Each writes at `path` (a temporary of run_bag.h's: the file, or the folder,
// which must not exist); throws std::runtime_error when it cannot.
void write_ros2_mcap_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result);
// `name` names the .db3 file inside the folder (the bag's final name).
void write_ros2_sqlite_run_bag(const std::string& folder, const std::string& name, const EstimationSetup& setup,
                               const RunResult& result);

}  // namespace driftlab
