// SPDX-License-Identifier: Apache-2.0
// The messages of a run's bag (the ROS 1 classes, run_bag_sink.h) written
// as ROS 2 would: CDR in the layout of each type's ROS 2 definition
// (Header without seq, builtin_interfaces/Time), the type's ROS 2 name, and
// its definition with those it uses, as an MCAP file's ros2msg schema holds
// it. Decoding is bag_message_decode.h's, so a bag written here reads back bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/logs/run_bag_sink.h"

namespace driftlab {

std::vector<std::uint8_t> cdr_of(const std_msgs::String& m);
std::vector<std::uint8_t> cdr_of(const std_msgs::UInt8& m);
std::vector<std::uint8_t> cdr_of(const std_msgs::UInt8MultiArray& m);
std::vector<std::uint8_t> cdr_of(const rosgraph_msgs::Clock& m);
std::vector<std::uint8_t> cdr_of(const tf2_msgs::TFMessage& m);
std::vector<std::uint8_t> cdr_of(const sensor_msgs::JointState& m);
std::vector<std::uint8_t> cdr_of(const geometry_msgs::PoseStamped& m);
std::vector<std::uint8_t> cdr_of(const nav_msgs::Odometry& m);
std::vector<std::uint8_t> cdr_of(const sensor_msgs::Range& m);
std::vector<std::uint8_t> cdr_of(const sensor_msgs::LaserScan& m);
std::vector<std::uint8_t> cdr_of(const nav_msgs::OccupancyGrid& m);

// "nav_msgs/Odometry" -> "nav_msgs/msg/Odometry".
std::string ros2_type_name(const std::string& ros1_type);
// The ros2msg text of a type (ROS 1 naming) and, after a line of 80 '=',
// "MSG: pkg/Type" and the definition of each type it uses; std::invalid_argument
// for a type not written here.
std::string ros2_message_definition(const std::string& ros1_type);

}  // namespace driftlab
