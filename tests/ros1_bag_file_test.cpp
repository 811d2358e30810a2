// SPDX-License-Identifier: Apache-2.0
// ROS 1 bags read by driftlab's own reader: bags rosbag_storage writes (LZ4,
// bz2, uncompressed) give the messages ROS's own serializer put in, a bag
// without its index (a recording cut short) is counted chunk by chunk and
// reads the same, and a definition other than ROS's, an index that lies
// about a chunk, or a message cut short is one error naming the bag.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/UInt8MultiArray.h>
#include <tf2_msgs/TFMessage.h>

#include "sim/logs/bag_message_decode.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/ros1_bag_file.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::error_of;
using driftlab::testing::read_file;
using driftlab::testing::TempDir;

ros::Time at_ns(std::uint64_t ns) {
  ros::Time t;
  t.fromNSec(ns);
  return t;
}

nav_msgs::Odometry odometry_message(int i) {
  nav_msgs::Odometry m;
  m.header.seq = 7u * static_cast<std::uint32_t>(i);
  m.header.stamp = at_ns(1'000'000'000ull + 10'000'000ull * static_cast<std::uint64_t>(i));
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = 0.1 * i;
  m.pose.pose.position.y = -0.03 * i;
  m.pose.pose.orientation.z = std::sin(0.01 * i);
  m.pose.pose.orientation.w = std::cos(0.01 * i);
  for (int k = 0; k < 36; ++k) m.pose.covariance[static_cast<std::size_t>(k)] = 1e-3 * k + i;
  m.twist.twist.linear.x = 0.5 + 1e-3 * i;
  m.twist.twist.angular.z = -0.25;
  return m;
}

tf2_msgs::TFMessage tf_message(int i) {
  tf2_msgs::TFMessage m;
  for (const char* child : {"odom", "base_link"}) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = at_ns(1'000'000'000ull + 10'000'000ull * static_cast<std::uint64_t>(i));
    t.header.frame_id = std::string(child) == "odom" ? "map" : "odom";
    t.child_frame_id = child;
    t.transform.translation.x = 0.2 * i;
    t.transform.rotation.w = 1.0;
    m.transforms.push_back(t);
  }
  return m;
}

// 3000 odometry messages (several chunks), tf, and joint states written out
// of time order, compressed as said.
std::string write_bag(TempDir& dir, const std::string& name, rosbag::compression::CompressionType compression) {
  rosbag::Bag bag(dir.path(name), rosbag::bagmode::Write);
  bag.setCompression(compression);
  for (int i = 0; i < 3000; ++i) {
    const nav_msgs::Odometry o = odometry_message(i);
    bag.write("/odom", o.header.stamp, o);
    bag.write("/tf", o.header.stamp, tf_message(i));
  }
  for (int i = 0; i < 4; ++i) {  // late: in the file after every odometry message
    sensor_msgs::JointState j;
    j.header.stamp = at_ns(1'000'000'000ull * static_cast<std::uint64_t>(4 - i));
    j.name = {"left", "right"};
    j.position = {1.0 * i, -2.0 * i};
    bag.write("/joint_states", j.header.stamp, j);
  }
  bag.close();
  return dir.path(name);
}

void expect_the_written_messages(const std::string& path) {
  const auto bag = open_bag(path);
  const std::vector<BagMessage> odometry = bag->read("/odom");
  ASSERT_EQ(odometry.size(), 3000u) << path;
  for (int i : {0, 1, 1777, 2999}) {
    const nav_msgs::Odometry want = odometry_message(i);
    const auto& o = std::get<OdometryMessage>(odometry[static_cast<std::size_t>(i)]);
    EXPECT_EQ(o.stamp.header_ns, static_cast<std::int64_t>(want.header.stamp.toNSec())) << path;
    EXPECT_EQ(o.stamp.receive_ns, o.stamp.header_ns) << path;
    EXPECT_EQ(o.frame_id, "odom");
    EXPECT_EQ(o.child_frame_id, "base_link");
    EXPECT_EQ(o.pose.position.y(), want.pose.pose.position.y);
    EXPECT_EQ(o.pose.orientation.z(), want.pose.pose.orientation.z);
    EXPECT_EQ(o.pose_covariance[35], want.pose.covariance[35]);
    EXPECT_EQ(o.linear_m_s.x(), want.twist.twist.linear.x);
    EXPECT_EQ(o.angular_rad_s.z(), -0.25);
  }
  const std::vector<BagMessage> tf = bag->read("/tf");
  ASSERT_EQ(tf.size(), 6000u);  // a transform an entry, a message's together
  EXPECT_EQ(std::get<TransformMessage>(tf[4001]).child_frame, "base_link");
  EXPECT_EQ(std::get<TransformMessage>(tf[4001]).parent_frame, "odom");
  EXPECT_EQ(std::get<TransformMessage>(tf[4001]).transform.position.x(), 0.2 * 2000);
  // Played in receive-time order, as the bag plays, though written last to first.
  const std::vector<BagMessage> joints = bag->read("/joint_states");
  ASSERT_EQ(joints.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& j = std::get<JointStateMessage>(joints[k]);
    EXPECT_EQ(j.stamp.receive_ns, 1'000'000'000ll * static_cast<std::int64_t>(k + 1));
    EXPECT_EQ(j.names, (std::vector<std::string>{"left", "right"}));
    EXPECT_EQ(j.positions[1], -2.0 * static_cast<double>(3 - k));
  }
  EXPECT_EQ(bag->find("/odom")->messages, 3000u);
  EXPECT_EQ(bag->find("/tf")->messages, 3000u);
}

TEST(Ros1BagFile, ReadsEveryCompressionRosbagWrites) {
  TempDir dir;
  expect_the_written_messages(write_bag(dir, "lz4.bag", rosbag::compression::LZ4));
  expect_the_written_messages(write_bag(dir, "bz2.bag", rosbag::compression::BZ2));
  expect_the_written_messages(write_bag(dir, "none.bag", rosbag::compression::Uncompressed));
}

// The bag header's index_pos field: "index_pos=" then 8 bytes.
std::size_t index_pos_field(const std::string& bytes) { return bytes.find("index_pos=") + 10; }

std::string written(TempDir& dir, const std::string& name, const std::string& bytes) {
  dir.write(name, bytes);
  return dir.path(name);
}

TEST(Ros1BagFile, ABagWithoutItsIndexIsCountedChunkByChunk) {
  TempDir dir;
  std::string bytes = read_file(write_bag(dir, "lz4.bag", rosbag::compression::LZ4));
  std::uint64_t index_position = 0;
  std::memcpy(&index_position, &bytes[index_pos_field(bytes)], 8);
  ASSERT_GT(index_position, 4096u);
  bytes.resize(index_position);  // what `rosbag record` leaves when it is killed between chunks
  const std::uint64_t zero = 0;
  std::memcpy(&bytes[index_pos_field(bytes)], &zero, 8);
  expect_the_written_messages(written(dir, "unindexed.bag", bytes));
}

// The top-level records of a bag: (offset, op, offset of its data, data length).
struct TopRecord {
  std::size_t offset;
  char op;
  std::size_t data_at;
  std::uint32_t data_length;
};
std::vector<TopRecord> top_records(const std::string& bytes) {
  std::vector<TopRecord> records;
  std::size_t at = 13;
  while (at + 4 <= bytes.size()) {
    std::uint32_t header = 0, data = 0;
    std::memcpy(&header, &bytes[at], 4);
    const std::size_t op = bytes.find("op=", at + 4);
    std::memcpy(&data, &bytes[at + 4 + header], 4);
    records.push_back({at, bytes[op + 3], at + 8 + header, data});
    at += 8 + header + data;
  }
  return records;
}

TEST(Ros1BagFile, ADefinitionOtherThanRossOrAnIndexThatLiesIsOneError) {
  TempDir dir;
  const std::string bytes = read_file(write_bag(dir, "none.bag", rosbag::compression::Uncompressed));
  // Another nav_msgs/Odometry: every copy of its MD5 sum changed.
  const std::string md5 = ros::message_traits::MD5Sum<nav_msgs::Odometry>::value();
  std::string other = bytes;
  for (std::size_t at = other.find(md5); at != std::string::npos; at = other.find(md5, at)) other[at] = other[at] == '0' ? '1' : '0';
  const std::string other_path = written(dir, "other.bag", other);
  EXPECT_EQ(error_of([&] { open_bag(other_path)->read("/odom"); }),
            other_path + ": topic /odom: its nav_msgs/Odometry messages have another definition (MD5 " +
                (md5[0] == '0' ? "1" : "0") + md5.substr(1) + ") than ROS's");
  // The first chunk info's first count one higher than its chunk holds.
  std::string lying = bytes;
  for (const TopRecord& r : top_records(bytes)) {
    if (r.op != 0x06) continue;
    std::uint32_t count = 0;
    std::memcpy(&count, &lying[r.data_at + 4], 4);
    ++count;
    std::memcpy(&lying[r.data_at + 4], &count, 4);
    break;
  }
  const std::string lying_path = written(dir, "lying.bag", lying);
  const auto bag = open_bag(lying_path);
  EXPECT_EQ(bag->find("/odom")->messages + bag->find("/tf")->messages + bag->find("/joint_states")->messages, 6005u);
  const std::string error = error_of([&] {
    bag->read("/odom");
    bag->read("/tf");
  });
  EXPECT_EQ(error.rfind(lying_path + ": is not a well-formed ROS 1 bag: at byte ", 0), 0u) << error;
  EXPECT_NE(error.find(", the chunk's messages differ from its chunk info's counts"), std::string::npos) << error;
}

// The ROS 1 decoder against ROS's own serializer, type by type.
template <typename T>
std::vector<std::uint8_t> serialized(const T& message) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(message));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, message);
  return bytes;
}

std::vector<BagMessage> decoded(const std::string& type, const std::vector<std::uint8_t>& bytes) {
  std::vector<BagMessage> out;
  decode_bag_message(MessageEncoding::kRos1, type, 42, bytes.data(), bytes.size(), &out);
  return out;
}

TEST(Ros1BagFile, MessagesDecodeAsRosSerializedThemAndOneCutShortIsAnError) {
  sensor_msgs::Range r;
  r.header.seq = 9;
  r.header.stamp = at_ns(5'000'000'123ull);
  r.header.frame_id = "sonar_3";
  r.field_of_view = 0.26f, r.min_range = 0.1f, r.max_range = 5.0f, r.range = 1.25f;
  const std::vector<BagMessage> ranges = decoded("sensor_msgs/Range", serialized(r));
  const auto& range = std::get<RangeMessage>(ranges.at(0));
  EXPECT_EQ(range.stamp.header_ns, 5'000'000'123);
  EXPECT_EQ(range.stamp.receive_ns, 42);
  EXPECT_EQ(range.frame_id, "sonar_3");
  EXPECT_EQ(range.min_range_m, 0.1f);
  EXPECT_EQ(range.max_range_m, 5.0f);
  EXPECT_EQ(range.range_m, 1.25f);

  sensor_msgs::LaserScan l;
  l.header.frame_id = "laser";
  l.angle_min = -1.5f, l.angle_max = 1.5f, l.angle_increment = 0.5f, l.range_min = 0.05f, l.range_max = 8.0f;
  l.ranges = {1.0f, 2.5f, std::numeric_limits<float>::infinity(), 0.3f, 7.0f, 8.0f, 0.0f};
  l.intensities = {1.0f, 2.0f};
  const std::vector<BagMessage> scans = decoded("sensor_msgs/LaserScan", serialized(l));
  const auto& scan = std::get<LaserScanMessage>(scans.at(0));
  EXPECT_EQ(scan.frame_id, "laser");
  EXPECT_EQ(scan.angle_min_rad, -1.5f);
  EXPECT_EQ(scan.angle_increment_rad, 0.5f);
  EXPECT_EQ(scan.range_max_m, 8.0f);
  EXPECT_EQ(scan.ranges_m, l.ranges);

  std_msgs::UInt8MultiArray kinds;
  kinds.layout.dim.resize(1);
  kinds.layout.dim[0].label = "beam";
  kinds.layout.dim[0].size = 3;
  kinds.data = {0, 3, 1};
  EXPECT_EQ(std::get<UInt8ArrayMessage>(decoded("std_msgs/UInt8MultiArray", serialized(kinds)).at(0)).values,
            (std::vector<std::uint8_t>{0, 3, 1}));

  const std::vector<BagMessage> transforms = decoded("tf2_msgs/TFMessage", serialized(tf_message(3)));
  ASSERT_EQ(transforms.size(), 2u);
  EXPECT_EQ(std::get<TransformMessage>(transforms[1]).parent_frame, "odom");
  EXPECT_EQ(std::get<TransformMessage>(transforms[1]).stamp.header_ns, 1'030'000'000);

  // Cut short anywhere it is read (all but the twist's covariance, left
  // unread), or a sequence longer than the bytes: a ConfigError, never a read past them.
  const std::vector<std::uint8_t> whole = serialized(odometry_message(5));
  ASSERT_EQ(whole.size(), 713u);
  for (std::size_t size : {std::size_t{0}, std::size_t{3}, std::size_t{20}, whole.size() / 2, whole.size() - 36 * 8 - 1}) {
    const std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(size));
    EXPECT_NE(error_of([&] { decoded("nav_msgs/Odometry", cut); }).find("the message ends early"), std::string::npos) << size;
  }
  std::vector<std::uint8_t> long_sequence = serialized(kinds);
  const std::uint32_t huge = 1'000'000'000;
  std::memcpy(&long_sequence[long_sequence.size() - 3 - 4], &huge, 4);  // the data's length
  EXPECT_NE(error_of([&] { decoded("std_msgs/UInt8MultiArray", long_sequence); }).find("a sequence of 1000000000 elements is longer"),
            std::string::npos);
}

}  // namespace
}  // namespace driftlab
