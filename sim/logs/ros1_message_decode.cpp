// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros1_message_decode.h"

#include <algorithm>

#include <ros/serialization.h>

namespace driftlab {

namespace {

BagStamp stamp_of(const ros::Time& header, const ros::Time& receive) {
  return {static_cast<std::int64_t>(header.toNSec()), static_cast<std::int64_t>(receive.toNSec())};
}

BagPose pose_of(const geometry_msgs::Pose& p) {
  BagPose pose;
  pose.position = {p.position.x, p.position.y, p.position.z};
  pose.orientation = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  return pose;
}

template <typename T>
void deserialized(const std::uint8_t* data, std::size_t size, const ros::Time& receive, std::vector<BagMessage>* out) {
  T message;
  ros::serialization::IStream stream(const_cast<std::uint8_t*>(data), static_cast<std::uint32_t>(size));
  ros::serialization::deserialize(stream, message);
  append_ros1(message, receive, out);
}

}  // namespace

void append_ros1(const nav_msgs::Odometry& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  OdometryMessage o;
  o.stamp = stamp_of(msg.header.stamp, receive);
  o.frame_id = msg.header.frame_id;
  o.child_frame_id = msg.child_frame_id;
  o.pose = pose_of(msg.pose.pose);
  std::copy(msg.pose.covariance.begin(), msg.pose.covariance.end(), o.pose_covariance.begin());
  const auto& twist = msg.twist.twist;
  o.linear_m_s = {twist.linear.x, twist.linear.y, twist.linear.z};
  o.angular_rad_s = {twist.angular.x, twist.angular.y, twist.angular.z};
  out->push_back(o);
}

void append_ros1(const sensor_msgs::Range& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  out->push_back(RangeMessage{stamp_of(msg.header.stamp, receive), msg.header.frame_id, msg.min_range, msg.max_range, msg.range});
}

void append_ros1(const geometry_msgs::PoseStamped& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  out->push_back(PoseStampedMessage{stamp_of(msg.header.stamp, receive), msg.header.frame_id, pose_of(msg.pose)});
}

void append_ros1(const geometry_msgs::PoseWithCovarianceStamped& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  PoseWithCovarianceStampedMessage p{stamp_of(msg.header.stamp, receive), msg.header.frame_id, pose_of(msg.pose.pose), {}};
  std::copy(msg.pose.covariance.begin(), msg.pose.covariance.end(), p.covariance.begin());
  out->push_back(p);
}

void append_ros1(const sensor_msgs::JointState& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  out->push_back(JointStateMessage{stamp_of(msg.header.stamp, receive), msg.name, msg.position});
}

void append_ros1(const std_msgs::UInt8& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  out->push_back(UInt8Message{stamp_of(receive, receive), msg.data});
}

void append_ros1(const sensor_msgs::LaserScan& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  LaserScanMessage l;
  l.stamp = stamp_of(msg.header.stamp, receive);
  l.frame_id = msg.header.frame_id;
  l.angle_min_rad = msg.angle_min, l.angle_increment_rad = msg.angle_increment;
  l.range_min_m = msg.range_min, l.range_max_m = msg.range_max;
  l.ranges_m = msg.ranges;
  out->push_back(std::move(l));
}

void append_ros1(const std_msgs::UInt8MultiArray& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  out->push_back(UInt8ArrayMessage{stamp_of(receive, receive), msg.data});
}

void append_ros1(const tf2_msgs::TFMessage& msg, const ros::Time& receive, std::vector<BagMessage>* out) {
  for (const geometry_msgs::TransformStamped& t : msg.transforms) {
    TransformMessage transform;
    transform.stamp = stamp_of(t.header.stamp, receive);
    transform.parent_frame = t.header.frame_id;
    transform.child_frame = t.child_frame_id;
    transform.transform.position = {t.transform.translation.x, t.transform.translation.y, t.transform.translation.z};
    transform.transform.orientation =
        Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z);
    out->push_back(transform);
  }
}

void decode_ros1_message(const std::string& type, std::int64_t receive_ns, const std::uint8_t* data, std::size_t size,
                         std::vector<BagMessage>* out) {
  ros::Time receive;
  receive.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(receive_ns, 0)));
  if (type == "nav_msgs/Odometry") deserialized<nav_msgs::Odometry>(data, size, receive, out);
  if (type == "sensor_msgs/Range") deserialized<sensor_msgs::Range>(data, size, receive, out);
  if (type == "geometry_msgs/PoseStamped") deserialized<geometry_msgs::PoseStamped>(data, size, receive, out);
  if (type == "geometry_msgs/PoseWithCovarianceStamped") deserialized<geometry_msgs::PoseWithCovarianceStamped>(data, size, receive, out);
  if (type == "sensor_msgs/JointState") deserialized<sensor_msgs::JointState>(data, size, receive, out);
  if (type == "std_msgs/UInt8") deserialized<std_msgs::UInt8>(data, size, receive, out);
  if (type == "tf2_msgs/TFMessage") deserialized<tf2_msgs::TFMessage>(data, size, receive, out);
  if (type == "sensor_msgs/LaserScan") deserialized<sensor_msgs::LaserScan>(data, size, receive, out);
  if (type == "std_msgs/UInt8MultiArray") deserialized<std_msgs::UInt8MultiArray>(data, size, receive, out);
}

}  // namespace driftlab
