// SPDX-License-Identifier: Apache-2.0
// Where a run's messages go when it is written as a bag (`driftlab run
// --bag`): the run is turned into ROS messages once (run_bag_messages.h),
// each handed to a sink of the format asked for: a ROS 1 bag, or a ROS 2
// bag (CDR) as an MCAP file or a rosbag2 folder (ros2_bag_writer.h). The
// messages are the ROS 1 classes of Debian's message headers; a ROS 2 sink
// serializes each in the layout of its ROS 2 definition.
#pragma once

#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt8.h>
#include <std_msgs/UInt8MultiArray.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

namespace driftlab {

class RunBagSink {
 public:
  virtual ~RunBagSink() = default;
  // `receive` is the time the bag says it received the message.
  virtual void write(const std::string& topic, const ros::Time& receive, const std_msgs::String& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const std_msgs::UInt8& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const std_msgs::UInt8MultiArray& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const rosgraph_msgs::Clock& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const tf2_msgs::TFMessage& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const sensor_msgs::JointState& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const geometry_msgs::PoseStamped& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const nav_msgs::Odometry& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const sensor_msgs::Range& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const sensor_msgs::LaserScan& m) = 0;
  virtual void write(const std::string& topic, const ros::Time& receive, const nav_msgs::OccupancyGrid& m) = 0;
  // The map's outline for rviz's Marker display: ROS 1 bags only (a ROS 2
  // Marker's fields differ from one distribution to the next).
  virtual void write(const std::string& topic, const ros::Time& receive, const visualization_msgs::MarkerArray& m) = 0;
};

}  // namespace driftlab
