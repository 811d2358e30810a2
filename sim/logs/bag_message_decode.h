// SPDX-License-Identifier: Apache-2.0
// A bag message's serialized bytes decoded into driftlab's bag messages: one
// decoder a message type, reading through a cursor of either encoding:
//   CDR, ROS 2's (a rosbag2 SQLite blob, an MCAP `cdr` message), through
//     eProsima's Fast CDR, in the layout of the ROS 2 definitions;
//   ROS 1's serialization (a ROS 1 bag's messages, an MCAP `ros1` message):
//     little-endian and unaligned, a string its length then its bytes, a time
//     two 32-bit words, a Header led by its seq.
// The definitions are the same field for field (ROS 2's Range appends
// `variance`, left unread), so one decoder serves both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/logs/bag_reader.h"

namespace driftlab {

inline constexpr std::size_t kMostBagMessageBytes = 64u << 20;  // a message larger than this is no odometry or sonar

enum class MessageEncoding { kCdr, kRos1 };

// Appends the message(s) of one serialized message of `type` (ROS 1 naming,
// "nav_msgs/Odometry"; a TFMessage gives one a transform). Throws
// ConfigError for bytes that end early or a sequence longer than its bytes
// (for CDR, Fast CDR's exception where the bytes end early).
void decode_bag_message(MessageEncoding encoding, const std::string& type, std::int64_t receive_ns, const void* data,
                        std::size_t size, std::vector<BagMessage>* out);

// "nav_msgs/msg/Odometry" -> "nav_msgs/Odometry".
std::string ros1_type_name(const std::string& ros2_type);

}  // namespace driftlab
