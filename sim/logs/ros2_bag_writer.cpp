// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros2_bag_writer.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include <sqlite3.h>

#include "sim/logs/mcap_writer.h"
#include "sim/logs/ros2_message_encode.h"
#include "sim/logs/run_bag_messages.h"

namespace driftlab {

namespace {

namespace fs = std::filesystem;

// The QoS a topic's publisher offers, as rosbag2 records it (its integer
// form, which every distribution from Humble reads): `ros2 bag play`
// publishes each topic so. The map, the static transforms and the scenario
// are latched (transient local, the last message kept for a late
// subscriber, as map_server and static_transform_publisher offer them);
// every other topic is reliable and volatile, rclcpp's default. Durations
// are left unspecified (0), which means the middleware's default.
std::string offered_qos_profiles(const std::string& topic) {
  const bool latched = topic == "/map" || topic == "/tf_static" || topic == "/driftlab/scenario";
  const std::string unspecified = "\n    sec: 0\n    nsec: 0\n";
  return std::string("- history: 1\n  depth: ") + (latched ? "1" : "10") + "\n  reliability: 1\n  durability: " + (latched ? "1" : "2") +
         "\n  deadline:" + unspecified + "  lifespan:" + unspecified + "  liveliness: 1\n  liveliness_lease_duration:" + unspecified +
         "  avoid_ros_namespace_conventions: false";
}

// Every message as its ROS 2 type and CDR bytes; a format's sink stores them.
class Ros2Sink : public RunBagSink {
 public:
  void write(const std::string& t, const ros::Time& r, const std_msgs::String& m) override { put(t, "std_msgs/String", r, cdr_of(m)); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8& m) override { put(t, "std_msgs/UInt8", r, cdr_of(m)); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8MultiArray& m) override {
    put(t, "std_msgs/UInt8MultiArray", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const rosgraph_msgs::Clock& m) override {
    put(t, "rosgraph_msgs/Clock", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const tf2_msgs::TFMessage& m) override {
    put(t, "tf2_msgs/TFMessage", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::JointState& m) override {
    put(t, "sensor_msgs/JointState", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const geometry_msgs::PoseStamped& m) override {
    put(t, "geometry_msgs/PoseStamped", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::Odometry& m) override { put(t, "nav_msgs/Odometry", r, cdr_of(m)); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::Range& m) override { put(t, "sensor_msgs/Range", r, cdr_of(m)); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::LaserScan& m) override {
    put(t, "sensor_msgs/LaserScan", r, cdr_of(m));
  }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::OccupancyGrid& m) override {
    put(t, "nav_msgs/OccupancyGrid", r, cdr_of(m));
  }
  void write(const std::string&, const ros::Time&, const visualization_msgs::MarkerArray&) override {}

 protected:
  // `type` in ROS 1 naming.
  virtual void put(const std::string& topic, const std::string& type, const ros::Time& receive, const std::vector<std::uint8_t>& cdr) = 0;
};

class McapSink : public Ros2Sink {
 public:
  explicit McapSink(const std::string& path) : mcap_(path, McapWriterOptions{}) {}
  void close() { mcap_.close(); }

 private:
  void put(const std::string& topic, const std::string& type, const ros::Time& receive, const std::vector<std::uint8_t>& cdr) override {
    auto channel = channels_.find(topic);
    if (channel == channels_.end()) {
      auto schema = schemas_.find(type);
      if (schema == schemas_.end()) {
        schema = schemas_.emplace(type, mcap_.add_schema(ros2_type_name(type), "ros2msg", ros2_message_definition(type))).first;
      }
      channel = channels_.emplace(topic, mcap_.add_channel(topic, "cdr", schema->second, {{"offered_qos_profiles", offered_qos_profiles(topic)}}))
                    .first;
    }
    mcap_.write(channel->second, receive.toNSec(), receive.toNSec(), cdr.data(), cdr.size());
  }
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
};

// rosbag2's sqlite3 storage, its tables as every distribution from Foxy reads them.
class SqliteSink : public Ros2Sink {
 public:
  explicit SqliteSink(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
      throw std::runtime_error(path + ": cannot be created");
    }
    exec("PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; BEGIN;"
         "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, serialization_format TEXT NOT NULL,"
         " offered_qos_profiles TEXT NOT NULL);"
         "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
    if (sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &insert_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(path + ": " + sqlite3_errmsg(db_));
    }
  }
  ~SqliteSink() override {
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
  }
  void close() {
    exec("CREATE INDEX timestamp_idx ON messages (timestamp ASC); COMMIT;");
  }
  struct Topic {
    int id = 0;
    std::string type;
    std::uint64_t count = 0;
  };
  const std::map<std::string, Topic>& topics() const { return topics_; }
  std::uint64_t first_ns = 0, last_ns = 0, messages = 0;

 private:
  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string why = error ? error : "unknown";
      sqlite3_free(error);
      throw std::runtime_error(path_ + ": " + why);
    }
  }
  void put(const std::string& topic, const std::string& type, const ros::Time& receive, const std::vector<std::uint8_t>& cdr) override {
    auto t = topics_.find(topic);
    if (t == topics_.end()) {
      Topic entry{static_cast<int>(topics_.size()) + 1, ros2_type_name(type), 0};
      sqlite3_stmt* add = nullptr;  // bound, not spliced: a name may hold a quote
      sqlite3_prepare_v2(db_, "INSERT INTO topics VALUES(?, ?, ?, 'cdr', ?)", -1, &add, nullptr);
      sqlite3_bind_int(add, 1, entry.id);
      sqlite3_bind_text(add, 2, topic.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(add, 3, entry.type.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(add, 4, offered_qos_profiles(topic).c_str(), -1, SQLITE_TRANSIENT);
      const int done = sqlite3_step(add);
      sqlite3_finalize(add);
      if (done != SQLITE_DONE) throw std::runtime_error(path_ + ": " + sqlite3_errmsg(db_));
      t = topics_.emplace(topic, entry).first;
    }
    const auto ns = static_cast<sqlite3_int64>(receive.toNSec());
    sqlite3_reset(insert_);
    sqlite3_bind_int(insert_, 1, t->second.id);
    sqlite3_bind_int64(insert_, 2, ns);
    sqlite3_bind_blob(insert_, 3, cdr.data(), static_cast<int>(cdr.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert_) != SQLITE_DONE) throw std::runtime_error(path_ + ": " + sqlite3_errmsg(db_));
    ++t->second.count;
    first_ns = messages == 0 ? receive.toNSec() : std::min<std::uint64_t>(first_ns, receive.toNSec());
    last_ns = std::max<std::uint64_t>(last_ns, receive.toNSec());
    ++messages;
  }
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::map<std::string, Topic> topics_;
};

}  // namespace

void write_ros2_mcap_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result) {
  McapSink sink(path);
  write_run_messages(setup, result, &sink);
  sink.close();
}

void write_ros2_sqlite_run_bag(const std::string& folder, const std::string& name, const EstimationSetup& setup,
                               const RunResult& result) {
  if (!fs::create_directory(folder)) throw std::runtime_error(folder + ": cannot be created");
  const std::string db3 = name + "_0.db3";
  SqliteSink sink((fs::path(folder) / db3).string());
  write_run_messages(setup, result, &sink);
  sink.close();
  // metadata.yaml as rosbag2 writes it (version 5: Humble's), so `ros2 bag info` and `play` take the folder.
  std::ofstream meta(fs::path(folder) / "metadata.yaml");
  meta << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
       << "  duration:\n    nanoseconds: " << sink.last_ns - sink.first_ns << "\n"
       << "  starting_time:\n    nanoseconds_since_epoch: " << sink.first_ns << "\n"
       << "  message_count: " << sink.messages << "\n  topics_with_message_count:\n";
  for (const auto& [topic, t] : sink.topics()) {
    std::string qos;  // a double-quoted YAML string, its line breaks escaped
    for (const char c : offered_qos_profiles(topic)) qos += c == '\n' ? std::string("\\n") : std::string(1, c);
    meta << "    - topic_metadata:\n        name: " << topic << "\n        type: " << t.type
         << "\n        serialization_format: cdr\n        offered_qos_profiles: \"" << qos << "\"\n      message_count: " << t.count << "\n";
  }
  meta << "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - " << db3 << "\n"
       << "  files:\n    - path: " << db3 << "\n      starting_time:\n        nanoseconds_since_epoch: " << sink.first_ns
       << "\n      duration:\n        nanoseconds: " << sink.last_ns - sink.first_ns << "\n      message_count: " << sink.messages
       << "\n";
  meta.close();
  if (!meta) throw std::runtime_error(folder + "/metadata.yaml: cannot be written");
}

}  // namespace driftlab
