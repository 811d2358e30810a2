// SPDX-License-Identifier: Apache-2.0
// Recorded robot data in ROS bags, decoded into driftlab's own message
// structs: ROS 1 bags (.bag, through Debian's rosbag_storage and the ROS
// message headers; no ROS installation or master) and ROS 2 bags stored as
// SQLite (.db3 files, or the folder holding them and metadata.yaml; CDR
// messages through eProsima's Fast CDR), and MCAP files (.mcap, alone or a
// rosbag2 folder's; CDR or ROS 1 messages). Each gives the same messages:
//   nav_msgs/Odometry, sensor_msgs/Range, geometry_msgs/PoseStamped,
//   geometry_msgs/PoseWithCovarianceStamped, sensor_msgs/JointState,
//   tf2_msgs/TFMessage (/tf and /tf_static), sensor_msgs/LaserScan, and
//   std_msgs/UInt8 and UInt8MultiArray (driftlab's own bags give each sonar
//   reading's kind and each scan's beams' kinds so),
// each with its header stamp and the bag's receive time, in bag order.
#pragma once

#include <cstddef>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

namespace driftlab {

// Both times in whole nanoseconds: the message's header stamp and the time the
// bag received it.
struct BagStamp {
  std::int64_t header_ns = 0;
  std::int64_t receive_ns = 0;
};

struct BagPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // as stored: not normalized
};

// A pose's 6×6 covariance as ROS lays it out: row-major over (x, y, z, roll,
// pitch, yaw), 36 entries; a first entry of -1 says it is unknown. On the
// heap, so that BagMessage is the size of its small members (152 bytes, not
// 496: a long bag's /tf read faster by a third).
using RosPoseCovariance = std::vector<double>;
constexpr std::size_t kRosPoseCovarianceEntries = 36;

struct OdometryMessage {  // nav_msgs/Odometry
  BagStamp stamp;
  std::string frame_id, child_frame_id;
  BagPose pose;                                                 // in frame_id
  RosPoseCovariance pose_covariance = RosPoseCovariance(kRosPoseCovarianceEntries, 0.0);
  Eigen::Vector3d linear_m_s = Eigen::Vector3d::Zero();         // twist, in child_frame_id
  Eigen::Vector3d angular_rad_s = Eigen::Vector3d::Zero();
};

struct RangeMessage {  // sensor_msgs/Range
  BagStamp stamp;
  std::string frame_id;
  double min_range_m = 0.0, max_range_m = 0.0, range_m = 0.0;  // float32 in the message
};

struct PoseStampedMessage {  // geometry_msgs/PoseStamped
  BagStamp stamp;
  std::string frame_id;
  BagPose pose;
};

struct PoseWithCovarianceStampedMessage {  // geometry_msgs/PoseWithCovarianceStamped
  BagStamp stamp;
  std::string frame_id;
  BagPose pose;
  RosPoseCovariance covariance = RosPoseCovariance(kRosPoseCovarianceEntries, 0.0);
};
struct JointStateMessage {  // sensor_msgs/JointState
  BagStamp stamp;
  std::vector<std::string> names;
  std::vector<double> positions;
};

struct TransformMessage {  // one geometry_msgs/TransformStamped of a tf2_msgs/TFMessage
  BagStamp stamp;
  std::string parent_frame, child_frame;
  BagPose transform;  // X_parent_child
};

struct UInt8Message {  // std_msgs/UInt8: no header, so its stamp is the receive time
  BagStamp stamp;
  std::uint8_t value = 0;
};

struct LaserScanMessage {  // sensor_msgs/LaserScan
  BagStamp stamp;
  std::string frame_id;
  double angle_min_rad = 0.0, angle_increment_rad = 0.0, range_min_m = 0.0, range_max_m = 0.0;  // float32 in the message
  std::vector<float> ranges_m;
};

struct UInt8ArrayMessage {  // std_msgs/UInt8MultiArray (its layout left aside): driftlab's laser return kinds
  BagStamp stamp;  // the receive time: no header
  std::vector<std::uint8_t> values;
};

using BagMessage = std::variant<OdometryMessage, RangeMessage, PoseStampedMessage, PoseWithCovarianceStampedMessage,
                                JointStateMessage, TransformMessage, UInt8Message, LaserScanMessage, UInt8ArrayMessage>;

struct BagTopic {
  std::string name;
  std::string type;  // "nav_msgs/Odometry" (ROS 2's "nav_msgs/msg/Odometry" is read as this)
  std::size_t messages = 0;
};

// The most messages driftlab reads from one topic (as many as a text log's records).
constexpr std::size_t kMostBagMessages = 50'000'000;

// Handed each message in turn; it may move from it.
using BagMessageVisitor = std::function<void(BagMessage& message)>;

class BagReader {
 public:
  virtual ~BagReader() = default;
  const std::string& path() const { return path_; }
  const std::vector<BagTopic>& topics() const { return topics_; }
  // Nullptr when the bag has no such topic.
  const BagTopic* find(const std::string& topic) const;
  // Every message of `topic` in bag order (receive-time order; a TFMessage
  // gives one entry a transform), each decoded as it is handed on. Throws
  // ConfigError naming the bag, topic and message for a missing topic, a type
  // driftlab does not read, or a message that does not decode.
  virtual void for_each(const std::string& topic, const BagMessageVisitor& visit) = 0;
  // for_each's messages, all of them.
  std::vector<BagMessage> read(const std::string& topic);

 protected:
  explicit BagReader(std::string path) : path_(std::move(path)) {}
  // The topic `read` is asked for, once it is known to be one driftlab reads
  // and of a size it reads; throws ConfigError otherwise.
  const BagTopic* readable_topic(const std::string& topic) const;
  std::string path_;
  std::vector<BagTopic> topics_;
};

// The message types driftlab reads, for messages: "nav_msgs/Odometry, ...".
const char* bag_message_types();
bool is_readable_bag_type(const std::string& type);

// Opens a ROS 1 bag, a ROS 2 .db3 file, an MCAP file, or a ROS 2 bag folder, told apart by
// their first bytes (and a folder's metadata.yaml); throws ConfigError
// naming the file for anything else, an unreadable file or a bag that does
// not open.
std::unique_ptr<BagReader> open_bag(const std::string& path);

// A rosbag2 folder's metadata.yaml: its storage ("sqlite3" or "mcap") and its
// files, in order; ConfigError at the key for anything else.
struct Rosbag2Metadata {
  std::string storage;
  std::vector<std::string> files;
  bool zstd_files = false;     // compression_format zstd, compression_mode FILE (rosbag2_compression.h)
  bool zstd_messages = false;  // ... MESSAGE
  // topics_with_message_count, by topic name (empty when it is not given):
  // what a reader need not count, and a bound it then holds the files to.
  std::map<std::string, std::size_t> message_counts;
};
Rosbag2Metadata read_rosbag2_metadata(const std::string& folder);

// The reader of each format (open_bag chooses).
std::unique_ptr<BagReader> open_ros1_bag(const std::string& path);
std::unique_ptr<BagReader> open_ros2_bag(const std::string& path);
// An MCAP file, or (`metadata` given) a rosbag2 folder's MCAP files as one bag.
std::unique_ptr<BagReader> open_mcap_bag(const std::string& path, const Rosbag2Metadata* metadata = nullptr);



}  // namespace driftlab
