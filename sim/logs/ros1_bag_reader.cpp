// SPDX-License-Identifier: Apache-2.0
// ROS 1 bags through rosbag_storage, once their record structure is checked
// (ros1_bag_check.h): the bag's own index gives its topics and types, and each
// message is deserialized into its generated ROS class (checked by MD5 sum),
// then copied into driftlab's structs.
#include <algorithm>
#include <exception>
#include <map>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/ros1_bag_check.h"
#include "sim/logs/ros1_message_decode.h"
#include "sim/logs/ros_console.h"

namespace driftlab {

namespace {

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
    if (type == "nav_msgs/Odometry") append_ros1(*as<nav_msgs::Odometry>(m), receive, out);
    if (type == "sensor_msgs/Range") append_ros1(*as<sensor_msgs::Range>(m), receive, out);
    if (type == "geometry_msgs/PoseStamped") append_ros1(*as<geometry_msgs::PoseStamped>(m), receive, out);
    if (type == "geometry_msgs/PoseWithCovarianceStamped") append_ros1(*as<geometry_msgs::PoseWithCovarianceStamped>(m), receive, out);
    if (type == "sensor_msgs/JointState") append_ros1(*as<sensor_msgs::JointState>(m), receive, out);
    if (type == "std_msgs/UInt8") append_ros1(*as<std_msgs::UInt8>(m), receive, out);
    if (type == "tf2_msgs/TFMessage") append_ros1(*as<tf2_msgs::TFMessage>(m), receive, out);
    if (type == "sensor_msgs/LaserScan") append_ros1(*as<sensor_msgs::LaserScan>(m), receive, out);
    if (type == "std_msgs/UInt8MultiArray") append_ros1(*as<std_msgs::UInt8MultiArray>(m), receive, out);
  }

  mutable rosbag::Bag bag_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path) { return std::make_unique<Ros1BagReader>(path); }

}  // namespace driftlab
