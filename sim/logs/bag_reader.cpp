// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/bag_reader.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

namespace {

const char* const kTypes[] = {"nav_msgs/Odometry",      "sensor_msgs/Range",  "geometry_msgs/PoseStamped",
                              "geometry_msgs/PoseWithCovarianceStamped", "sensor_msgs/JointState", "tf2_msgs/TFMessage",
                              "std_msgs/UInt8", "sensor_msgs/LaserScan", "std_msgs/UInt8MultiArray"};

constexpr std::size_t kMostBagFiles = 10'000;

}  // namespace

Rosbag2Metadata read_rosbag2_metadata(const std::string& folder) {
  const std::string metadata = (std::filesystem::path(folder) / "metadata.yaml").string();
  YAML::Node yaml = load_yaml_file(metadata);
  YamlMap root(yaml, metadata, "");
  YamlMap info = root.map("rosbag2_bagfile_information");
  Rosbag2Metadata out;
  out.storage = info.string("storage_identifier", "sqlite3");
  if (out.storage != "sqlite3" && out.storage != "mcap") {
    info.fail("storage_identifier", "is '" + out.storage + "': driftlab reads ROS 2 bags stored as sqlite3 or mcap");
  }
  // Empty when the bag is not compressed, as rosbag2 writes them.
  const auto maybe_empty = [&](const char* key) {
    if (!info.has(key)) return std::string();
    const YAML::Node value = info.value(key);
    if (!value.IsScalar()) info.fail(key, "must be a string");
    return value.Scalar();
  };
  const std::string format = maybe_empty("compression_format");
  std::string mode = maybe_empty("compression_mode");
  for (char& c : mode) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (format != "" && format != "zstd") info.fail("compression_format", "is '" + format + "': rosbag2 compresses with zstd only");
  if (format == "zstd" && mode != "FILE" && mode != "MESSAGE") {
    info.fail("compression_mode", "must be FILE or MESSAGE with compression_format zstd, got '" + mode + "'");
  }
  out.zstd_files = format == "zstd" && mode == "FILE";
  out.zstd_messages = format == "zstd" && mode == "MESSAGE";
  const YAML::Node list = info.value("relative_file_paths");
  if (!list || !list.IsSequence() || list.size() == 0) info.fail("relative_file_paths", "must list the bag's files");
  if (list.size() > kMostBagFiles) info.fail("relative_file_paths", "lists over 10,000 files");
  for (const YAML::Node& entry : list) {
    if (!entry.IsScalar()) info.fail("relative_file_paths", "must be a list of file names");
    out.files.push_back((std::filesystem::path(folder) / entry.as<std::string>()).string());
  }
  if (info.has("topics_with_message_count")) {
    const std::vector<YAML::Node> topics = info.sequence("topics_with_message_count");
    for (std::size_t i = 0; i < topics.size(); ++i) {
      const std::string where = info.field("topics_with_message_count") + "[" + std::to_string(i) + "]";
      YamlMap entry(topics[i], metadata, where);
      const std::string name = entry.map("topic_metadata").required_string("name");
      if (!entry.has("message_count")) entry.fail("message_count", "is missing");
      out.message_counts[name] += static_cast<std::size_t>(entry.integer("message_count", 0, 0, static_cast<std::int64_t>(kMostBagMessages)));
    }
  }
  return out;
}

const BagTopic* BagReader::find(const std::string& topic) const {
  for (const BagTopic& t : topics_) {
    if (t.name == topic) return &t;
  }
  return nullptr;
}

const BagTopic* BagReader::readable_topic(const std::string& topic_name) const {
  const BagTopic* topic = find(topic_name);
  if (!topic) throw ConfigError({path_, 0, 0}, "has no topic " + topic_name);
  if (!is_readable_bag_type(topic->type)) {
    throw ConfigError({path_, 0, 0}, "topic " + topic_name + " holds " + topic->type + " messages; driftlab reads " +
                                         bag_message_types());
  }
  if (topic->messages > kMostBagMessages) {
    throw ConfigError({path_, 0, 0}, "topic " + topic_name + " holds " + std::to_string(topic->messages) + " messages, over the " +
                                         std::to_string(kMostBagMessages) + " driftlab reads");
  }
  return topic;
}

std::vector<BagMessage> BagReader::read(const std::string& topic) {
  std::vector<BagMessage> messages;
  if (const BagTopic* t = find(topic)) messages.reserve(std::min(t->messages, kMostBagMessages));
  for_each(topic, [&](BagMessage& m) { messages.push_back(std::move(m)); });
  return messages;
}

const char* bag_message_types() {
  return "nav_msgs/Odometry, sensor_msgs/Range, geometry_msgs/PoseStamped, geometry_msgs/PoseWithCovarianceStamped, "
         "sensor_msgs/JointState, tf2_msgs/TFMessage, sensor_msgs/LaserScan, std_msgs/UInt8 and std_msgs/UInt8MultiArray";
}

bool is_readable_bag_type(const std::string& type) {
  for (const char* known : kTypes) {
    if (type == known) return true;
  }
  return false;
}

std::unique_ptr<BagReader> open_bag(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    if (!std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml", error)) {
      throw ConfigError({path, 0, 0}, "is a folder without metadata.yaml: not a ROS 2 bag");
    }
    const Rosbag2Metadata metadata = read_rosbag2_metadata(path);
    if (metadata.storage == "mcap") {
      for (const std::string& file : metadata.files) check_input_file(file);
      return open_mcap_bag(path, &metadata);
    }
    return open_ros2_bag(path);
  }
  check_input_file(path);
  char head[16] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(head, sizeof head);
  if (!in && in.gcount() == 0) throw ConfigError({path, 0, 0}, "cannot be read");
  if (std::memcmp(head, "#ROSBAG V2.0\n", 13) == 0) return open_ros1_bag(path);
  if (std::memcmp(head, "SQLite format 3", 16) == 0) return open_ros2_bag(path);
  if (std::memcmp(head, "#ROSBAG V", 9) == 0) throw ConfigError({path, 0, 0}, "is a ROS bag of a version other than 2.0");
  if (std::memcmp(head, "\x89MCAP0\r\n", 8) == 0) return open_mcap_bag(path);
  if (std::memcmp(head, "\x89MCAP", 5) == 0) throw ConfigError({path, 0, 0}, "is an MCAP file of a major version other than 0");
  throw ConfigError({path, 0, 0}, "is not a ROS bag: neither a ROS 1 bag (#ROSBAG V2.0), a ROS 2 SQLite file nor an MCAP file");
}

}  // namespace driftlab
