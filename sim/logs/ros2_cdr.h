// SPDX-License-Identifier: Apache-2.0
// ROS 2 messages serialized as CDR (a rosbag2 SQLite bag's blobs, an MCAP
// file's `cdr` messages): decoded field by field with eProsima's Fast CDR in
// the layout of the ROS 2 definitions, into driftlab's bag messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/logs/bag_reader.h"

namespace driftlab {

inline constexpr std::size_t kMostCdrMessageBytes = 64u << 20;  // a message larger than this is no odometry or sonar

// Appends the message(s) of one CDR blob of `type` (ROS 1 naming,
// "nav_msgs/Odometry": a TFMessage gives one a transform). Throws ConfigError
// for a sequence longer than the blob, eprosima's exception for a blob that
// ends early.
void decode_cdr_message(const std::string& type, std::int64_t receive_ns, const void* data, std::size_t size,
                        std::vector<BagMessage>* out);

// "nav_msgs/msg/Odometry" -> "nav_msgs/Odometry".
std::string ros1_type_name(const std::string& ros2_type);

}  // namespace driftlab
