// SPDX-License-Identifier: Apache-2.0
// ROS 1 messages (the generated classes of Debian's message headers) copied
// into driftlab's bag messages, and ROS 1 serialized bytes (an MCAP file's
// `ros1` messages) deserialized into them first. A ROS 1 bag's reader hands
// its instantiated messages to the same copies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/UInt8.h>
#include <std_msgs/UInt8MultiArray.h>
#include <tf2_msgs/TFMessage.h>

#include "sim/logs/bag_reader.h"

namespace driftlab {

void append_ros1(const nav_msgs::Odometry& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const sensor_msgs::Range& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const geometry_msgs::PoseStamped& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const geometry_msgs::PoseWithCovarianceStamped& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const sensor_msgs::JointState& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const std_msgs::UInt8& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const sensor_msgs::LaserScan& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const std_msgs::UInt8MultiArray& msg, const ros::Time& receive, std::vector<BagMessage>* out);
void append_ros1(const tf2_msgs::TFMessage& msg, const ros::Time& receive, std::vector<BagMessage>* out);  // a message a transform

// Deserializes one message of `type` (a type driftlab reads) and appends it;
// throws ros::serialization's exception for bytes that end early.
void decode_ros1_message(const std::string& type, std::int64_t receive_ns, const std::uint8_t* data, std::size_t size,
                         std::vector<BagMessage>* out);

}  // namespace driftlab
