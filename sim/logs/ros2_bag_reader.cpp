// SPDX-License-Identifier: Apache-2.0
// ROS 2 bags stored as SQLite (rosbag2's sqlite3 storage): the topics table
// names each topic's type and serialization, the messages table holds each
// message's receive time (ns) and its CDR bytes, which Fast CDR decodes
// field by field in the layout of the ROS 2 message definitions. A bag
// folder's metadata.yaml lists its .db3 files, read in order.
#include <cstring>
#include <filesystem>
#include <map>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <sqlite3.h>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/bag_reader.h"

namespace driftlab {

namespace {

namespace fs = std::filesystem;
using eprosima::fastcdr::Cdr;

constexpr std::size_t kMostBagFiles = 10'000;
constexpr std::size_t kMostMessageBytes = 64u << 20;  // a message larger than this is no odometry or sonar

// Decodes one CDR message, refusing a sequence longer than its bytes could hold.
class CdrMessage {
 public:
  CdrMessage(const void* data, std::size_t size)
      : size_(size), buffer_(static_cast<char*>(const_cast<void*>(data)), size),
        cdr_(buffer_, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR) {
    cdr_.read_encapsulation();
  }
  template <typename T>
  T get() {
    T value;
    cdr_ >> value;
    return value;
  }
  std::string text() { return get<std::string>(); }
  std::int64_t stamp_ns() {
    const std::int32_t sec = get<std::int32_t>();
    const std::uint32_t nanosec = get<std::uint32_t>();
    return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec;
  }
  std::uint32_t count(std::size_t element_bytes) {
    const std::uint32_t n = get<std::uint32_t>();
    if (static_cast<double>(n) * static_cast<double>(element_bytes) > static_cast<double>(remaining())) {
      throw ConfigError({}, "a sequence of " + std::to_string(n) + " elements is longer than the message");
    }
    return n;
  }
  Eigen::Vector3d vector3() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  Eigen::Quaterniond quaternion() {
    const double x = get<double>(), y = get<double>(), z = get<double>(), w = get<double>();
    return Eigen::Quaterniond(w, x, y, z);
  }
  BagPose pose() {
    BagPose p;
    p.position = vector3();
    p.orientation = quaternion();
    return p;
  }

 private:
  std::size_t remaining() const { return size_ - cdr_.getSerializedDataLength(); }
  std::size_t size_;
  eprosima::fastcdr::FastBuffer buffer_;
  Cdr cdr_;
};

void decode(const std::string& type, std::int64_t receive_ns, const void* data, std::size_t size,
            std::vector<BagMessage>* out) {
  CdrMessage m(data, size);
  BagStamp stamp;
  stamp.receive_ns = receive_ns;
  if (type == "tf2_msgs/TFMessage") {
    const std::uint32_t n = m.count(8 + 4 + 4 + 4 + 7 * 8);
    for (std::uint32_t i = 0; i < n; ++i) {
      TransformMessage t;
      t.stamp = stamp;
      t.stamp.header_ns = m.stamp_ns();
      t.parent_frame = m.text();
      t.child_frame = m.text();
      t.transform.position = m.vector3();
      t.transform.orientation = m.quaternion();
      out->push_back(t);
    }
    return;
  }
  if (type == "std_msgs/UInt8") {
    stamp.header_ns = receive_ns;
    out->push_back(UInt8Message{stamp, m.get<std::uint8_t>()});
    return;
  }
  stamp.header_ns = m.stamp_ns();
  const std::string frame_id = m.text();
  if (type == "nav_msgs/Odometry") {
    OdometryMessage o;
    o.stamp = stamp;
    o.frame_id = frame_id;
    o.child_frame_id = m.text();
    o.pose = m.pose();
    for (double& c : o.pose_covariance) c = m.get<double>();
    o.linear_m_s = m.vector3();
    o.angular_rad_s = m.vector3();
    out->push_back(o);
  } else if (type == "sensor_msgs/Range") {
    RangeMessage r;
    r.stamp = stamp;
    r.frame_id = frame_id;
    m.get<std::uint8_t>();  // radiation_type
    m.get<float>();         // field_of_view
    r.min_range_m = m.get<float>();
    r.max_range_m = m.get<float>();
    r.range_m = m.get<float>();
    out->push_back(r);
  } else if (type == "geometry_msgs/PoseStamped") {
    out->push_back(PoseStampedMessage{stamp, frame_id, m.pose()});
  } else if (type == "geometry_msgs/PoseWithCovarianceStamped") {
    PoseWithCovarianceStampedMessage p{stamp, frame_id, m.pose(), {}};
    for (double& c : p.covariance) c = m.get<double>();
    out->push_back(p);
  } else if (type == "sensor_msgs/JointState") {
    JointStateMessage j;
    j.stamp = stamp;
    const std::uint32_t names = m.count(5);
    for (std::uint32_t i = 0; i < names; ++i) j.names.push_back(m.text());
    const std::uint32_t positions = m.count(8);
    for (std::uint32_t i = 0; i < positions; ++i) j.positions.push_back(m.get<double>());
    out->push_back(j);
  }
}

class Database {
 public:
  explicit Database(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw ConfigError({path, 0, 0}, "does not open as SQLite: " + why);
    }
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  sqlite3* get() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db.get(), sql, -1, &statement_, nullptr) != SQLITE_OK) {
      throw ConfigError({path, 0, 0}, std::string("is not a rosbag2 SQLite file: ") + sqlite3_errmsg(db.get()));
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return statement_; }
  bool step(const std::string& path) {
    const int rc = sqlite3_step(statement_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw ConfigError({path, 0, 0}, std::string("cannot be read: ") + sqlite3_errstr(rc));
  }
  std::string text(int column) const {
    const unsigned char* t = sqlite3_column_text(statement_, column);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

struct Ros2Topic {
  std::int64_t id = 0;
  std::string file;
};

class Ros2BagReader : public BagReader {
 public:
  explicit Ros2BagReader(const std::string& path) : BagReader(path) {
    files_ = database_files(path);
    std::map<std::string, BagTopic> topics;
    for (const std::string& file : files_) {
      check_input_file(file);
      Database db(file);
      Statement list(db, "SELECT id, name, type, serialization_format FROM topics", file);
      while (list.step(file)) {
        const std::string name = list.text(1);
        const std::string type = ros1_type_name(list.text(2));
        const std::string format = list.text(3);
        if (format != "cdr") throw ConfigError({file, 0, 0}, "topic " + name + " is serialized as '" + format + "', not CDR");
        BagTopic& topic = topics[name];
        if (!topic.type.empty() && topic.type != type) {
          throw ConfigError({file, 0, 0}, "topic " + name + " holds both " + topic.type + " and " + type + " messages");
        }
        topic.name = name;
        topic.type = type;
        ids_[name].push_back({sqlite3_column_int64(list.get(), 0), file});
      }
      Statement counts(db, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", file);
      while (counts.step(file)) {
        for (auto& [name, entries] : ids_) {
          for (const Ros2Topic& entry : entries) {
            if (entry.file == file && entry.id == sqlite3_column_int64(counts.get(), 0)) {
              topics[name].messages += static_cast<std::size_t>(sqlite3_column_int64(counts.get(), 1));
            }
          }
        }
      }
    }
    for (auto& [name, topic] : topics) topics_.push_back(topic);
  }

  std::vector<BagMessage> read(const std::string& topic_name) override {
    const BagTopic* topic = readable_topic(topic_name);
    std::vector<BagMessage> messages;
    std::size_t index = 0;
    for (const Ros2Topic& entry : ids_.at(topic_name)) {
      Database db(entry.file);
      Statement select(db, "SELECT timestamp, data FROM messages WHERE topic_id = ? ORDER BY timestamp, id", entry.file);
      sqlite3_bind_int64(select.get(), 1, entry.id);
      while (select.step(entry.file)) {
        ++index;
        const void* data = sqlite3_column_blob(select.get(), 1);
        const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(select.get(), 1));
        const std::string where = "topic " + topic_name + ", message " + std::to_string(index) + ": ";
        if (size > kMostMessageBytes) throw ConfigError({entry.file, 0, 0}, where + "over 64 MB");
        try {
          decode(topic->type, sqlite3_column_int64(select.get(), 0), data, size, &messages);
        } catch (const ConfigError& e) {
          throw ConfigError({entry.file, 0, 0}, where + "does not decode: " + e.message());
        } catch (const eprosima::fastcdr::exception::Exception& e) {
          throw ConfigError({entry.file, 0, 0}, where + "does not decode as " + topic->type + ": " + e.what());
        }
      }
    }
    return messages;
  }

 private:
  // "nav_msgs/msg/Odometry" -> "nav_msgs/Odometry".
  static std::string ros1_type_name(const std::string& type) {
    const std::size_t at = type.find("/msg/");
    return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
  }

  static std::vector<std::string> database_files(const std::string& path) {
    std::error_code error;
    if (!fs::is_directory(path, error)) return {path};
    const std::string metadata = (fs::path(path) / "metadata.yaml").string();
    YAML::Node yaml = load_yaml_file(metadata);
    YamlMap root(yaml, metadata, "");
    YamlMap info = root.map("rosbag2_bagfile_information");
    const std::string storage = info.string("storage_identifier", "sqlite3");
    if (storage != "sqlite3") {
      info.fail("storage_identifier", "is '" + storage + "': driftlab reads ROS 2 bags stored as sqlite3 (convert with `ros2 bag convert`)");
    }
    const YAML::Node list = info.value("relative_file_paths");
    if (!list || !list.IsSequence() || list.size() == 0) info.fail("relative_file_paths", "must list the bag's .db3 files");
    if (list.size() > kMostBagFiles) info.fail("relative_file_paths", "lists over 10,000 files");
    std::vector<std::string> files;
    for (const YAML::Node& entry : list) {
      if (!entry.IsScalar()) info.fail("relative_file_paths", "must be a list of file names");
      files.push_back((fs::path(path) / entry.as<std::string>()).string());
    }
    return files;
  }

  std::vector<std::string> files_;
  std::map<std::string, std::vector<Ros2Topic>> ids_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros2_bag(const std::string& path) { return std::make_unique<Ros2BagReader>(path); }

}  // namespace driftlab
