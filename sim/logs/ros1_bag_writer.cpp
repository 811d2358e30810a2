// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros1_bag_writer.h"

#include <rosbag/bag.h>

#include "sim/logs/ros_console.h"
#include "sim/logs/run_bag_messages.h"

namespace driftlab {

namespace {

class Ros1BagSink : public RunBagSink {
 public:
  explicit Ros1BagSink(const std::string& path) : bag_(path, rosbag::bagmode::Write) { bag_.setCompression(rosbag::compression::LZ4); }
  void close() { bag_.close(); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::String& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8MultiArray& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const rosgraph_msgs::Clock& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const tf2_msgs::TFMessage& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::JointState& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const geometry_msgs::PoseStamped& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::Odometry& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::Range& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::LaserScan& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::OccupancyGrid& m) override { bag_.write(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const visualization_msgs::MarkerArray& m) override { bag_.write(t, r, m); }

 private:
  rosbag::Bag bag_;
};

}  // namespace

void write_ros1_run_bag(const std::string& path, const EstimationSetup& setup, const RunResult& result) {
  CapturedRosConsole console;
  try {
    Ros1BagSink sink(path);
    write_run_messages(setup, result, &sink);
    sink.close();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + console.said());
  }
}

}  // namespace driftlab
