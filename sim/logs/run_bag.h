// SPDX-License-Identifier: Apache-2.0
// `driftlab run --bag PATH`: the run as a bag of the format its path names
// (run_bag_messages.h lists the topics):
//   NAME.bag    a ROS 1 bag (rosbag play)
//   NAME.mcap   an MCAP file of ROS 2 messages (ros2 bag play, Foxglove)
//   NAME/       (no ending) a rosbag2 folder of SQLite storage (ros2 bag play)
// Written to a temporary beside the path and renamed at the end: a failed
// write leaves nothing that passes for a bag. A path that holds anything but
// a bag driftlab wrote is refused, and left as it is.
#pragma once

#include <string>

#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

enum class RunBagFormat { kRos1, kRos2Mcap, kRos2Sqlite };

// std::invalid_argument for another ending (".db3": name the folder instead).
RunBagFormat run_bag_format(const std::string& path);

// `result` must hold every record and encoder reading (RunOptions::keep_encoder_readings,
// no keep_last). Throws std::runtime_error when it cannot write, or when
// `path` holds what driftlab did not write.
void write_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result);

// True when `path` is a bag driftlab wrote, of any of the formats (it has
// /driftlab/scenario; a folder holds only its metadata.yaml and .db3).
bool is_driftlab_bag(const std::string& path);

}  // namespace driftlab
