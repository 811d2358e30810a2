// SPDX-License-Identifier: Apache-2.0
// A replay's logs from a ROS bag: the messages of the topics a replay config
// names, turned into the records of the text formats, so that every rule of
// those (repeats, order, gaps, interpolation) applies unchanged.
//   odometry  nav_msgs/Odometry: its twist (v = linear.x, ω = angular.z, in
//             the child frame) as velocities, or its pose as increments (the
//             motion between consecutive poses, §3.4); sensor_msgs/JointState:
//             the two wheel joints' positions (rad, or ticks) as ticks
//   sonar     sensor_msgs/Range, the transducer found by the message's
//             frame_id (the robot's sonar link of that name, or a table);
//             +Inf or a range at or past the maximum is a max-range reading
//             (REP 117), −Inf a reading at the minimum range
//   truth     geometry_msgs/PoseStamped or nav_msgs/Odometry (its pose), or
//             the /tf transform from one frame to another, through /tf_static
// Stamps are the header's unless `stamps: receive` asks for the bag's receive
// time. Yaw is taken from each quaternion (exactly 2·atan2(z, w) for a
// planar one).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/log_text.h"
#include "sim/logs/odometry_log.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

struct BagOdometrySource {
  std::string topic;
  SourcePosition topic_where;  // of `topic` in the config, for errors about the topic's type
  bool receive_stamps = false;
  // JointState only: the wheel joints (default: the robot's), and whether their positions are ticks (default rad).
  std::vector<std::string> joints;
  bool positions_in_ticks = false;
};

struct BagSonarSource {
  std::vector<std::string> topics;  // empty: every sensor_msgs/Range topic of the bag
  std::map<std::string, int> transducers;  // frame_id -> the robot's sonar index; empty: by link name
  std::string kind_topic;  // std_msgs/UInt8, one a reading in order (driftlab's own bags); empty: none
  bool receive_stamps = false;
  SourcePosition where;  // of the config's sonar section
};

struct BagLaserSource {
  std::string topic = "/scan";  // sensor_msgs/LaserScan
  std::string kind_topic;       // std_msgs/UInt8MultiArray, each scan's beams' kinds in order (driftlab's bags); empty: none
  bool receive_stamps = false;
  SourcePosition where;  // of the config's laser section
};

struct BagTruthSource {
  std::string topic;  // PoseStamped or Odometry; empty: tf
  std::string tf_parent, tf_child;
  std::vector<std::string> tf_topics = {"/tf", "/tf_static"};
  bool receive_stamps = false;
  SourcePosition where;  // of the config's truth section
};

// The odometry records in `format`'s columns, and the format they are in
// (increments from an Odometry's pose come as poses). Throws ConfigError.
std::vector<LogRecord> bag_odometry_records(BagReader& bag, const BagOdometrySource& source,
                                            const EstimationSetup& setup, OdometryLogFormat* format);
// Records in the sonar log's columns (t_s transducer range_m max_range kind).
std::vector<LogRecord> bag_sonar_records(BagReader& bag, const BagSonarSource& source, const EstimationSetup& setup);
// The scans of a LaserScan topic as a laser log's (laser_log.h): as many
// beams as the robot's laser, each range clamped to its maximum (+Inf,
// nothing returned, is the maximum); the kinds from `kind_topic` when given.
// ConfigError at the bag, topic and message (or the config's section).
std::vector<LaserScanRecord> bag_laser_records(BagReader& bag, const BagLaserSource& source, const EstimationSetup& setup);
// Records in the plain truth columns (t_s x_m y_m theta_rad).
std::vector<LogRecord> bag_truth_records(BagReader& bag, const BagTruthSource& source);

// The yaw of a rotation: 2·atan2(z, w) when it turns about z alone, else
// atan2(2(wz + xy), 1 − 2(y² + z²)) of the normalized quaternion.
double yaw_of(const Eigen::Quaterniond& q);

}  // namespace driftlab
