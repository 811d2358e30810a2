// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros1_bag_writer.h"

#include <memory>

#include <rosbag/bag.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "sim/logs/ros_console.h"
#include "sim/logs/run_bag_messages.h"

namespace driftlab {

namespace {

class Ros1BagSink : public RunBagSink {
 public:
  explicit Ros1BagSink(const std::string& path) : bag_(std::make_unique<rosbag::Bag>(path, rosbag::bagmode::Write)) {
    bag_->setCompression(rosbag::compression::LZ4);
  }
  // A bag whose write failed (a full disk) would try again to write its
  // index when destroyed, and throw from the destructor (std::terminate,
  // exit 134): it is let go instead. Its file is removed by the caller, and
  // its descriptor, with the space, goes when driftlab exits on the error.
  ~Ros1BagSink() {
    if (!failed_) return;
    rosbag::Bag* abandoned = bag_.release();
#if defined(__SANITIZE_ADDRESS__)
    __lsan_ignore_object(abandoned);  // let go on purpose: no leak to report
#endif
    static_cast<void>(abandoned);
  }
  void close() {
    failed_ = true;
    bag_->close();
    failed_ = false;
  }
  void write(const std::string& t, const ros::Time& r, const std_msgs::String& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const std_msgs::UInt8MultiArray& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const rosgraph_msgs::Clock& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const tf2_msgs::TFMessage& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::JointState& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const geometry_msgs::PoseStamped& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::Odometry& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::Range& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const sensor_msgs::LaserScan& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const nav_msgs::OccupancyGrid& m) override { write_message(t, r, m); }
  void write(const std::string& t, const ros::Time& r, const visualization_msgs::MarkerArray& m) override { write_message(t, r, m); }

 private:
  template <typename Message>
  void write_message(const std::string& topic, const ros::Time& time, const Message& message) {
    failed_ = true;
    bag_->write(topic, time, message);
    failed_ = false;
  }

  std::unique_ptr<rosbag::Bag> bag_;
  bool failed_ = false;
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
