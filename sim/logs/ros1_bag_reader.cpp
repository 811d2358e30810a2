// SPDX-License-Identifier: Apache-2.0
// ROS 1 bags read by driftlab's own walk of the format (ros1_bag_file.h),
// their messages decoded by bag_message_decode.h once each connection's MD5
// sum is found to be that of the ROS message headers' definition.
// rosbag_storage read them before: on a 21-minute log its View spent 77% of
// the time in roslz4's checksum, decompressing chunks again as it fetched
// messages, and took 38 times as long as the same log as text.
#include <map>
#include <set>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/UInt8.h>
#include <std_msgs/UInt8MultiArray.h>
#include <tf2_msgs/TFMessage.h>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/read_progress.h"
#include "sim/logs/ros1_bag_file.h"
#include "sim/logs/serialized_messages.h"
#include "sim/logs/bag_message_decode.h"

namespace driftlab {

namespace {

// The MD5 sum of the ROS message headers' definition of `type` (a type
// driftlab reads): the definition bag_message_decode.h decodes.
std::string ros1_md5sum(const std::string& type) {
  using ros::message_traits::MD5Sum;
  if (type == "nav_msgs/Odometry") return MD5Sum<nav_msgs::Odometry>::value();
  if (type == "sensor_msgs/Range") return MD5Sum<sensor_msgs::Range>::value();
  if (type == "geometry_msgs/PoseStamped") return MD5Sum<geometry_msgs::PoseStamped>::value();
  if (type == "geometry_msgs/PoseWithCovarianceStamped") return MD5Sum<geometry_msgs::PoseWithCovarianceStamped>::value();
  if (type == "sensor_msgs/JointState") return MD5Sum<sensor_msgs::JointState>::value();
  if (type == "std_msgs/UInt8") return MD5Sum<std_msgs::UInt8>::value();
  if (type == "tf2_msgs/TFMessage") return MD5Sum<tf2_msgs::TFMessage>::value();
  if (type == "sensor_msgs/LaserScan") return MD5Sum<sensor_msgs::LaserScan>::value();
  if (type == "std_msgs/UInt8MultiArray") return MD5Sum<std_msgs::UInt8MultiArray>::value();
  return "";
}

class Ros1BagReader : public BagReader {
 public:
  explicit Ros1BagReader(const std::string& path) : BagReader(path), file_(path) {
    std::map<std::string, BagTopic> topics;
    for (const auto& [id, connection] : file_.connections()) {
      BagTopic& topic = topics[connection.topic];
      if (!topic.type.empty() && topic.type != connection.type) {
        throw ConfigError({path, 0, 0}, "topic " + connection.topic + " holds both " + topic.type + " and " + connection.type + " messages");
      }
      topic.name = connection.topic;
      topic.type = connection.type;
      topic.messages += connection.messages;
    }
    for (auto& [name, topic] : topics) topics_.push_back(topic);
  }

  void for_each(const std::string& topic_name, const BagMessageVisitor& visit) override {
    const BagTopic* topic = readable_topic(topic_name);
    std::set<std::uint32_t> wanted;
    for (const auto& [id, connection] : file_.connections()) {
      if (connection.topic != topic_name) continue;
      const std::string md5sum = ros1_md5sum(connection.type);
      if (connection.md5sum != md5sum && connection.md5sum != "*") {
        throw ConfigError({path_, 0, 0}, "topic " + topic_name + ": its " + connection.type + " messages have another definition (MD5 " +
                                             connection.md5sum + ") than ROS's");
      }
      wanted.insert(id);
    }
    // Gathered, then decoded: a message's two steps of work.
    ReadProgressReporter progress(path_ + ", topic " + topic_name, 2 * topic->messages);
    SerializedMessages serialized;
    serialized.reserve(topic->messages);
    file_.read(wanted, [&](std::int64_t receive_ns, std::uint32_t, const std::uint8_t* data, std::size_t size) {
      serialized.add(receive_ns, MessageEncoding::kRos1, data, size);
      progress.at(serialized.size());
    });
    std::vector<BagMessage> decoded;
    serialized.for_each_in_time_order([&](std::size_t index, std::int64_t receive_ns, MessageEncoding encoding, const std::uint8_t* data,
                                          std::size_t size) {
      progress.at(topic->messages + index);
      decoded.clear();
      try {
        decode_bag_message(encoding, topic->type, receive_ns, data, size, &decoded);
      } catch (const ConfigError& e) {
        throw ConfigError({path_, 0, 0}, "topic " + topic_name + ", message " + std::to_string(index) + ": does not decode: " + e.message());
      }
      for (BagMessage& m : decoded) visit(m);
    });
  }

 private:
  Ros1BagFile file_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path) { return std::make_unique<Ros1BagReader>(path); }

}  // namespace driftlab
