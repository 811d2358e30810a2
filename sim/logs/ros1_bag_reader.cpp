// SPDX-License-Identifier: Apache-2.0
// ROS 1 bags through rosbag_storage, once their record structure is checked
// (ros1_bag_check.h): the bag's own index gives its topics and types, and each
// message is deserialized into its generated ROS class (checked by MD5 sum),
// then copied into driftlab's structs.
#include <algorithm>
#include <exception>
#include <map>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/UInt8.h>
#include <tf2_msgs/TFMessage.h>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/ros1_bag_check.h"
#include "sim/logs/ros_console.h"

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

class Ros1BagReader : public BagReader {
 public:
  explicit Ros1BagReader(const std::string& path) : BagReader(path) {
    check_ros1_bag_structure(path);  // before rosbag_storage parses a byte of it
    CapturedRosConsole console;
    try {
      bag_.open(path, rosbag::bagmode::Read);
      rosbag::View all(bag_);
      std::map<std::string, BagTopic> topics;
      for (const rosbag::ConnectionInfo* connection : all.getConnections()) {
        BagTopic& topic = topics[connection->topic];
        if (!topic.type.empty() && topic.type != connection->datatype) {
          throw ConfigError({path, 0, 0}, "topic " + connection->topic + " holds both " + topic.type + " and " +
                                              connection->datatype + " messages");
        }
        topic.name = connection->topic;
        topic.type = connection->datatype;
      }
      for (auto& [name, topic] : topics) {
        topic.messages = rosbag::View(bag_, rosbag::TopicQuery(name)).size();
        topics_.push_back(topic);
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      throw ConfigError({path, 0, 0}, std::string("is not a readable ROS 1 bag: ") + e.what() + console.said());
    }
  }

  std::vector<BagMessage> read(const std::string& topic_name) override {
    readable_topic(topic_name);
    std::vector<BagMessage> messages;
    std::size_t index = 0;
    CapturedRosConsole console;
    try {
      for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topic_name))) {
        ++index;
        decode(m, &messages);
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      throw ConfigError({path_, 0, 0}, "topic " + topic_name + ", message " + std::to_string(index) +
                                           ": does not decode: " + e.what() + console.said());
    }
    return messages;
  }

 private:
  template <typename T>
  boost::shared_ptr<T> as(const rosbag::MessageInstance& m) const {
    boost::shared_ptr<T> message = m.instantiate<T>();
    if (!message) {
      throw ConfigError({path_, 0, 0}, "topic " + m.getTopic() + ": its " + m.getDataType() +
                                           " messages have another definition (MD5 " + m.getMD5Sum() + ") than ROS's");
    }
    return message;
  }

  void decode(const rosbag::MessageInstance& m, std::vector<BagMessage>* out) const {
    const std::string& type = m.getDataType();
    const ros::Time receive = m.getTime();
    if (type == "nav_msgs/Odometry") {
      const auto msg = as<nav_msgs::Odometry>(m);
      OdometryMessage o;
      o.stamp = stamp_of(msg->header.stamp, receive);
      o.frame_id = msg->header.frame_id;
      o.child_frame_id = msg->child_frame_id;
      o.pose = pose_of(msg->pose.pose);
      std::copy(msg->pose.covariance.begin(), msg->pose.covariance.end(), o.pose_covariance.begin());
      const auto& twist = msg->twist.twist;
      o.linear_m_s = {twist.linear.x, twist.linear.y, twist.linear.z};
      o.angular_rad_s = {twist.angular.x, twist.angular.y, twist.angular.z};
      out->push_back(o);
    } else if (type == "sensor_msgs/Range") {
      const auto msg = as<sensor_msgs::Range>(m);
      out->push_back(RangeMessage{stamp_of(msg->header.stamp, receive), msg->header.frame_id, msg->min_range,
                                  msg->max_range, msg->range});
    } else if (type == "geometry_msgs/PoseStamped") {
      const auto msg = as<geometry_msgs::PoseStamped>(m);
      out->push_back(PoseStampedMessage{stamp_of(msg->header.stamp, receive), msg->header.frame_id, pose_of(msg->pose)});
    } else if (type == "geometry_msgs/PoseWithCovarianceStamped") {
      const auto msg = as<geometry_msgs::PoseWithCovarianceStamped>(m);
      PoseWithCovarianceStampedMessage p{stamp_of(msg->header.stamp, receive), msg->header.frame_id, pose_of(msg->pose.pose), {}};
      std::copy(msg->pose.covariance.begin(), msg->pose.covariance.end(), p.covariance.begin());
      out->push_back(p);
    } else if (type == "sensor_msgs/JointState") {
      const auto msg = as<sensor_msgs::JointState>(m);
      out->push_back(JointStateMessage{stamp_of(msg->header.stamp, receive), msg->name, msg->position});
    } else if (type == "std_msgs/UInt8") {
      const auto msg = as<std_msgs::UInt8>(m);
      out->push_back(UInt8Message{stamp_of(receive, receive), msg->data});
    } else if (type == "tf2_msgs/TFMessage") {
      const auto msg = as<tf2_msgs::TFMessage>(m);
      for (const geometry_msgs::TransformStamped& t : msg->transforms) {
        TransformMessage transform;
        transform.stamp = stamp_of(t.header.stamp, receive);
        transform.parent_frame = t.header.frame_id;
        transform.child_frame = t.child_frame_id;
        transform.transform.position = {t.transform.translation.x, t.transform.translation.y, t.transform.translation.z};
        transform.transform.orientation = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x,
                                                             t.transform.rotation.y, t.transform.rotation.z);
        out->push_back(transform);
      }
    }
  }

  mutable rosbag::Bag bag_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path) { return std::make_unique<Ros1BagReader>(path); }

}  // namespace driftlab
