// SPDX-License-Identifier: Apache-2.0
// ROS bags as logs: bags written here with ROS's own libraries (rosbag_storage
// for ROS 1; SQLite and Fast CDR in rosbag2's layout for ROS 2), read back
// through a replay config, must give what the text logs' rules give; and a
// run's own bag must replay to the run's hash.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Range.h>
#include <sqlite3.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <yaml-cpp/yaml.h>
#include <zstd.h>

#include "estimators/dead_reckoning.h"
#include "sim/config/clock_ns.h"
#include "sim/config/config_error.h"
#include "sim/config/json_text.h"
#include "sim/logs/bag_log.h"
#include "sim/logs/log_replay.h"
#include "sim/logs/mcap_writer.h"
#include "sim/logs/run_bag.h"
#include "sim/logs/run_bag_messages.h"
#include "sim/logs/trajectory_file.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::error_of;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

ros::Time at(double t_s) {
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(ns_from_seconds(t_s)));
  return stamp;
}

geometry_msgs::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

nav_msgs::Odometry odometry(double t_s, double v, double w, double x = 0.0, double y = 0.0, double yaw = 0.0) {
  nav_msgs::Odometry m;
  m.header.stamp = at(t_s);
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.twist.twist.linear.x = v;
  m.twist.twist.angular.z = w;
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.orientation = yaw_quaternion(yaw);
  return m;
}

std::string config_head() {
  return "robot: " + source_path("robots/pioneer3dx.urdf") + "\nestimators: {dead_reckoning: {}}\n";
}

ReplayLogs logs_of(TempDir& dir, const std::string& name, const std::string& body) {
  return read_replay_logs(load_replay_config(dir.write(name, config_head() + body)));
}

// Velocities with an exact repeat, a late stamp and a gap: the bag gives
// the text log's increments and counts bit for bit.
TEST(RosBag, OdometryTwistGivesTheTextLogsVelocitiesAndRules) {
  TempDir dir;
  const std::vector<std::array<double, 3>> lines = {{0.0, 0.0, 0.0}, {0.1, 0.5, 0.1}, {0.1, 0.5, 0.1}, {0.3, 0.5, 0.1},
                                                    {0.2, 0.4, 0.0}, {2.0, 0.5, 0.0}, {2.1, 0.5, 0.2}};
  std::string text;
  {
    rosbag::Bag bag(dir.path("v.bag"), rosbag::bagmode::Write);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto& [t, v, w] = lines[i];
      text += std::to_string(t) + " " + std::to_string(v) + " " + std::to_string(w) + "\n";
      bag.write("/odom", at(1.0 + 0.5 * static_cast<double>(i)), odometry(t, v, w));  // received in this order
    }
  }
  dir.write("v.txt", text);
  const ReplayLogs from_bag = logs_of(dir, "bag.yaml", "odometry: {bag: v.bag, topic: /odom, format: velocities}\n");
  const ReplayLogs from_text = logs_of(dir, "text.yaml", "odometry: {file: v.txt, format: velocities}\n");
  EXPECT_EQ(from_bag.odometry.repeats_dropped, 1u);
  EXPECT_EQ(from_bag.odometry.out_of_order, 1u);
  EXPECT_EQ(from_bag.odometry.gaps, 1u);
  EXPECT_EQ(from_bag.odometry.repeats_dropped, from_text.odometry.repeats_dropped);
  EXPECT_EQ(from_bag.odometry.out_of_order, from_text.odometry.out_of_order);
  EXPECT_EQ(from_bag.odometry.gaps, from_text.odometry.gaps);
  ASSERT_EQ(from_bag.odometry.increments.size(), from_text.odometry.increments.size());
  for (std::size_t i = 0; i < from_bag.odometry.increments.size(); ++i) {
    EXPECT_EQ(from_bag.odometry.increments[i].t_s, from_text.odometry.increments[i].t_s) << i;
    EXPECT_EQ(from_bag.odometry.increments[i].increment.delta_s_m, from_text.odometry.increments[i].increment.delta_s_m) << i;
    EXPECT_EQ(from_bag.odometry.increments[i].increment.delta_theta_rad,
              from_text.odometry.increments[i].increment.delta_theta_rad) << i;
  }
  // The gap (0.3 s to 2.0 s) is not integrated.
  EXPECT_EQ(from_bag.odometry.increments[4].t_s, 2.0);
  EXPECT_EQ(from_bag.odometry.increments[4].increment.delta_s_m, 0.0);
}

// The odometry's poses along an arc, one message late: the arcs between them
// rebuild every pose (the arc integration is the exact inverse).
TEST(RosBag, OdometryPosesGiveIncrementsThatRebuildThePoses) {
  TempDir dir;
  const double radius = 2.0;
  std::vector<Pose2> poses;
  {
    rosbag::Bag bag(dir.path("p.bag"), rosbag::bagmode::Write);
    for (int i = 0; i <= 40; ++i) {
      const double a = 0.05 * i;
      poses.push_back({radius * std::sin(a), radius * (1.0 - std::cos(a)), wrap_angle(a)});
    }
    for (int i = 0; i <= 40; ++i) {
      const int k = i == 20 ? 21 : i == 21 ? 20 : i;  // 20 and 21 swapped
      const Pose2& p = poses[k];
      bag.write("/odom", at(10.0 + 0.1 * i), odometry(0.1 * k, 0.0, 0.0, p.x_m, p.y_m, p.theta_rad));
    }
  }
  const std::string config = dir.write("p.yaml", "robot: " + source_path("robots/pioneer3dx.urdf") +
                                                     "\nestimators: {dead_reckoning: {integration: arc}}\n"
                                                     "odometry: {bag: p.bag, topic: /odom, format: increments}\n");
  const ReplayLogs logs = read_replay_logs(load_replay_config(config));
  EXPECT_EQ(logs.odometry.format, OdometryLogFormat::kPoses);
  EXPECT_EQ(logs.odometry.out_of_order, 1u);
  Pose2 x;
  for (std::size_t i = 0; i < logs.odometry.increments.size(); ++i) {
    const OdometryIncrement& step = logs.odometry.increments[i].increment;
    EXPECT_NEAR(step.alpha_rad, 0.0, 1e-12);
    if (i > 0) {
      EXPECT_NEAR(step.delta_s_m, radius * 0.05, 1e-12) << i;  // the arc's length, not its chord
    }
    x = integrate_increment(x, step.delta_s_m, step.delta_theta_rad, OdometryIntegration::kArc);
    EXPECT_NEAR(x.distance_to(poses[i]), 0.0, 1e-12) << i;
    EXPECT_NEAR(wrap_angle(x.theta_rad - poses[i].theta_rad), 0.0, 1e-12) << i;
  }
  const RunResult result = replay_log(load_replay_config(config));
  EXPECT_NEAR(result.estimates.at(0).trajectory.back().pose.distance_to(poses.back()), 0.0, 1e-12);
}

// Wheel joints' angles in radians are ticks times 2π/N: the ticks come back exactly.
TEST(RosBag, JointStatesGiveTheirTicksBack) {
  TempDir dir;
  const double ticks_per_rev = 76600.0;  // the Pioneer's, in robots/pioneer3dx.urdf
  const std::vector<std::array<std::int64_t, 2>> ticks = {{0, 0}, {123, 130}, {98765, -4321}, {98765, -4321}, {1234567, 1234000}};
  {
    rosbag::Bag bag(dir.path("j.bag"), rosbag::bagmode::Write);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      sensor_msgs::JointState m;
      m.header.stamp = at(0.01 * static_cast<double>(i == 3 ? 2 : i));  // the fourth repeats the third
      m.name = {"caster", "right_wheel_joint", "left_wheel_joint"};  // in any order, among others
      m.position = {0.3, ticks[i][1] * 2.0 * M_PI / ticks_per_rev, ticks[i][0] * 2.0 * M_PI / ticks_per_rev};
      bag.write("/joint_states", at(1.0 + static_cast<double>(i)), m);
      m.name = {"l", "r"};
      m.position = {static_cast<double>(ticks[i][0]), static_cast<double>(ticks[i][1])};
      bag.write("/counts", at(1.0 + static_cast<double>(i)), m);
    }
  }
  const ReplayLogs logs = logs_of(dir, "j.yaml", "odometry: {bag: j.bag, topic: /joint_states, format: ticks}\n");
  ASSERT_EQ(logs.odometry.ticks.size(), 4u);  // the repeat dropped
  EXPECT_EQ(logs.odometry.repeats_dropped, 1u);
  EXPECT_EQ(logs.odometry.ticks[2].left_ticks, 98765);
  EXPECT_EQ(logs.odometry.ticks[2].right_ticks, -4321);
  EXPECT_EQ(logs.odometry.ticks[3].left_ticks, 1234567);
  EXPECT_EQ(logs.odometry.ticks[3].right_ticks, 1234000);
  const ReplayLogs counts =
      logs_of(dir, "c.yaml", "odometry: {bag: j.bag, topic: /counts, format: ticks, joints: [l, r], units: ticks}\n");
  EXPECT_EQ(counts.odometry.ticks[3].left_ticks, 1234567);
  EXPECT_EQ(error_of([&] { logs_of(dir, "w.yaml", "odometry: {bag: j.bag, topic: /counts, format: ticks}\n"); }),
            dir.path("j.bag") + ": topic /counts, message 1: has no joint left_wheel_joint");
  EXPECT_EQ(error_of([&] { logs_of(dir, "v.yaml", "odometry: {bag: j.bag, topic: /counts, format: velocities}\n"); }),
            dir.path("v.yaml") + ":3:31: odometry.topic: /counts is sensor_msgs/JointState, whose wheel positions give ticks "
                                 "(format: ticks)");
}

// Header stamps by default, the bag's receive times when told; stamps never set are an error that says what to do.
TEST(RosBag, HeaderStampsUnlessToldToUseReceiveTimes) {
  TempDir dir;
  {
    rosbag::Bag bag(dir.path("s.bag"), rosbag::bagmode::Write);
    for (int i = 0; i < 5; ++i) {
      bag.write("/odom", at(100.0 + 0.25 * i), odometry(0.1 * i, 0.2, 0.0));
      bag.write("/unset", at(100.0 + 0.25 * i), odometry(0.0, 0.2 + 0.1 * i, 0.0));
    }
  }
  const ReplayLogs header = logs_of(dir, "h.yaml", "odometry: {bag: s.bag, topic: /odom, format: velocities}\n");
  EXPECT_EQ(header.odometry.first_t_s, 0.0);
  EXPECT_EQ(header.odometry.last_t_s, 0.4);
  const ReplayLogs receive = logs_of(dir, "r.yaml", "odometry: {bag: s.bag, topic: /odom, format: velocities, stamps: receive}\n");
  EXPECT_EQ(receive.odometry.first_t_s, 100.0);
  EXPECT_EQ(receive.odometry.last_t_s, 101.0);
  EXPECT_EQ(error_of([&] { logs_of(dir, "u.yaml", "odometry: {bag: s.bag, topic: /unset, format: velocities}\n"); }),
            dir.path("s.bag") + ": topic /unset: every header stamp is zero; give `stamps: receive` to use the bag's receive times");
  EXPECT_EQ(error_of([&] { logs_of(dir, "x.yaml", "odometry: {bag: s.bag, topic: /odom, format: velocities, stamps: sent}\n"); }),
            dir.path("x.yaml") + ":3:66: odometry.stamps must be 'header' or 'receive', got 'sent'");
}

sensor_msgs::Range range(double t_s, const std::string& frame, float r) {
  sensor_msgs::Range m;
  m.header.stamp = at(t_s);
  m.header.frame_id = frame;
  m.min_range = 0.15f;
  m.max_range = 5.0f;
  m.range = r;
  return m;
}

// A Range's frame_id is its sonar by link name or by a table; +Inf and a
// range at the maximum are max-range readings (REP 117), −Inf the minimum.
TEST(RosBag, RangesFindTheirSonarsAndReadInfinitiesAsREP117Says) {
  TempDir dir;
  {
    rosbag::Bag bag(dir.path("r.bag"), rosbag::bagmode::Write);
    bag.write("/sonar", at(1.0), range(0.5, "sonar_3", 1.25f));
    bag.write("/sonar", at(1.1), range(0.3, "sonar_0", std::numeric_limits<float>::infinity()));  // earlier stamp: sorted
    bag.write("/sonar", at(1.2), range(0.7, "sonar_15", 5.0f));
    bag.write("/sonar", at(1.3), range(0.9, "sonar_7", -std::numeric_limits<float>::infinity()));
    bag.write("/front", at(1.4), range(1.0, "front_sonar", 2.5f));
  }
  const std::string odometry = "odometry: {file: o.txt, format: velocities}\n";
  dir.write("o.txt", "0 0 0\n2 0 0\n");
  const ReplayLogs logs = logs_of(dir, "r.yaml", odometry + "sonar: {bag: r.bag, topics: [/sonar], enabled: true}\n");
  ASSERT_EQ(logs.sonar.size(), 4u);
  EXPECT_EQ(logs.sonar[0].reading.t_s, 0.3);
  EXPECT_EQ(logs.sonar[0].reading.transducer, 0);
  EXPECT_TRUE(logs.sonar[0].reading.max_range);
  EXPECT_EQ(logs.sonar[0].reading.range_m, 5.0);  // the model's maximum
  EXPECT_EQ(logs.sonar[1].reading.transducer, 3);
  EXPECT_EQ(logs.sonar[1].reading.range_m, 1.25);
  EXPECT_FALSE(logs.sonar[1].reading.max_range);
  EXPECT_EQ(logs.sonar[1].kind, SonarReturnKind::kDirect);
  EXPECT_EQ(logs.sonar[2].reading.transducer, 15);
  EXPECT_TRUE(logs.sonar[2].reading.max_range);
  EXPECT_EQ(logs.sonar[2].kind, SonarReturnKind::kMaxRange);
  EXPECT_EQ(logs.sonar[3].reading.range_m, static_cast<double>(0.15f));
  EXPECT_FALSE(logs.sonar[3].reading.max_range);
  // Every Range topic when none is named: an unknown frame then says how to map it.
  EXPECT_EQ(error_of([&] { logs_of(dir, "a.yaml", odometry + "sonar: {bag: r.bag, enabled: true}\n"); }).rfind(
                dir.path("r.bag") + ": topic /front, message 1: frame_id 'front_sonar' is none of the robot's sonars (sonar_0, ", 0),
            0u);
  const ReplayLogs mapped =
      logs_of(dir, "m.yaml", odometry + "sonar: {bag: r.bag, topics: [/front], transducers: {front_sonar: 4}, enabled: true}\n");
  ASSERT_EQ(mapped.sonar.size(), 1u);
  EXPECT_EQ(mapped.sonar[0].reading.transducer, 4);
}

geometry_msgs::TransformStamped transform(double t_s, const std::string& parent, const std::string& child, double x, double y,
                                          double yaw) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = at(t_s);
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = x;
  m.transform.translation.y = y;
  m.transform.rotation = yaw_quaternion(yaw);
  return m;
}

// Truth from a PoseStamped, an Odometry's pose, or tf: one moving transform
// composed with static ones (a motion-capture body offset from base_link).
TEST(RosBag, TruthFromPosesOrFromTfThroughStaticFrames) {
  TempDir dir;
  {
    rosbag::Bag bag(dir.path("t.bag"), rosbag::bagmode::Write);
    tf2_msgs::TFMessage fixed;
    fixed.transforms = {transform(0.0, "body", "base_link", 0.0, -0.1, 0.0), transform(0.0, "world", "map", 1.0, 0.0, 0.0)};
    bag.write("/tf_static", at(0.5), fixed);
    for (int i = 0; i < 10; ++i) {
      const double t = 0.1 * i;
      tf2_msgs::TFMessage tf;
      tf.transforms = {transform(t, "map", "body", 0.2 * i, 0.0, M_PI / 2), transform(t, "odom", "other", 0.0, 0.0, 0.0)};
      bag.write("/tf", at(1.0 + t), tf);
      geometry_msgs::PoseStamped pose;
      pose.header.stamp = at(t);
      pose.pose.position.x = 0.5 * i;
      pose.pose.orientation = yaw_quaternion(0.1 * i);
      bag.write("/mocap", at(1.0 + t), pose);
    }
  }
  dir.write("o.txt", "0 0 0\n0.9 0 0\n");
  const std::string odometry = "odometry: {file: o.txt, format: velocities}\n";
  const ReplayLogs poses = logs_of(dir, "p.yaml", odometry + "truth: {bag: t.bag, topic: /mocap}\n");
  ASSERT_EQ(poses.truth.size(), 10u);
  EXPECT_EQ(poses.truth[4].pose.x_m, 2.0);
  EXPECT_NEAR(poses.truth[4].pose.theta_rad, 0.4, 1e-15);
  const ReplayLogs tf = logs_of(dir, "tf.yaml", odometry + "truth: {bag: t.bag, tf: {parent: map, child: base_link}}\n");
  ASSERT_EQ(tf.truth.size(), 10u);
  // base_link is 0.1 m to the body's right; the body faces +y, so base_link lies at +x of it.
  EXPECT_NEAR(tf.truth[3].pose.x_m, 0.6 + 0.1, 1e-12);
  EXPECT_NEAR(tf.truth[3].pose.y_m, 0.0, 1e-12);
  EXPECT_NEAR(tf.truth[3].pose.theta_rad, M_PI / 2, 1e-12);
  const ReplayLogs world = logs_of(dir, "w.yaml", odometry + "truth: {bag: t.bag, tf: {parent: world, child: base_link}}\n");
  EXPECT_NEAR(world.truth[3].pose.x_m, 1.7, 1e-12);
  const std::string no_path = error_of([&] { logs_of(dir, "n.yaml", odometry + "truth: {bag: t.bag, tf: {parent: map, child: other}}\n"); });
  EXPECT_EQ(no_path, dir.path("n.yaml") + ":4:8: truth.tf: frame other does not resolve to map: other -> odom has no parent in the bag's tf");
}

// A bag that is not one, a cut-off bag, a missing topic and a type driftlab does not read: one line each.
// A truth no robot can have (±1e308 m, or beyond 10,000 km) is bad input,
// named by its message, never scored as an overflow (NEES 0, in95 100%).
TEST(RosBag, AnAbsurdTruthIsRefusedWithItsMessage) {
  TempDir dir;
  for (const double x : {1e308, -1e308, 2e7}) {
    {
      rosbag::Bag bag(dir.path("far.bag"), rosbag::bagmode::Write);
      for (int i = 0; i < 5; ++i) {
        geometry_msgs::PoseStamped pose;
        pose.header.stamp = at(0.1 * i);
        pose.pose.position.x = i == 3 ? x : 0.1 * i;
        pose.pose.orientation = yaw_quaternion(0.0);
        bag.write("/mocap", at(1.0 + 0.1 * i), pose);
      }
    }
    dir.write("o.txt", "0 0 0\n0.9 0 0\n");
    const std::string error =
        error_of([&] { logs_of(dir, "far.yaml", "odometry: {file: o.txt, format: velocities}\ntruth: {bag: far.bag, topic: /mocap}\n"); });
    EXPECT_NE(error.find("topic /mocap, message 4: x_m must be a finite position within +-1e7 m (10,000 km), got "), std::string::npos)
        << x << ": " << error;
    const CommandResult r = run_driftlab("score " + dir.path("far.bag") + " " + dir.path("far.bag") + " --truth-topic /mocap --topic /mocap");
    EXPECT_EQ(r.exit_code, 2) << r.out;
  }
  dir.write("far.tum", "0 0 0 0 0 0 0 1\n0.1 0 1e308 0 0 0 0 1\n");
  const CommandResult text = run_driftlab("score " + dir.path("far.tum") + " " + dir.path("far.tum"));
  EXPECT_EQ(text.exit_code, 2) << text.out;
  EXPECT_NE(text.out.find(dir.path("far.tum") + ":2: y_m must be a finite position within +-1e7 m (10,000 km), got 1e+308"), std::string::npos)
      << text.out;
}

TEST(RosBag, MalformedBagsAndTopicsAreOneClearError) {
  TempDir dir;
  {
    rosbag::Bag bag(dir.path("ok.bag"), rosbag::bagmode::Write);
    for (int i = 0; i < 200; ++i) bag.write("/odom", at(1.0 + i), odometry(0.1 * i, 0.3, 0.0));
    std_msgs::String note;
    note.data = "hello";
    bag.write("/note", at(1.0), note);
    for (int i = 0; i < 3; ++i) {
      nav_msgs::Odometry m = odometry(0.1 * i, i == 1 ? std::nan("") : 0.3, 0.0);
      bag.write("/nan", at(1.0 + i), m);
      m = odometry(0.1 * i, 0.3, 0.0);
      m.pose.pose.orientation = geometry_msgs::Quaternion();  // all zero: a twist-only odometry's
      bag.write("/twist_only", at(1.0 + i), m);
    }
  }
  const std::string bytes = read_file(dir.path("ok.bag"));
  {
    std::ofstream cut(dir.path("cut.bag"), std::ios::binary);
    cut << bytes.substr(0, bytes.size() / 2);
  }
  dir.write("text.bag", "0 0 0\n");
  // The first record's first field made longer than its header: Debian's ros::Header::parse would read past it.
  std::string long_field = bytes;
  const std::uint32_t huge = 500000;
  std::memcpy(&long_field[13 + 4], &huge, 4);
  {
    std::ofstream out(dir.path("field.bag"), std::ios::binary);
    out << long_field;
  }
  const std::string odometry = "odometry: {bag: %s, topic: /odom, format: velocities}\n";
  const auto with = [&](const std::string& bag, const std::string& topic = "/odom") {
    return error_of([&] { logs_of(dir, "c.yaml", "odometry: {bag: " + bag + ", topic: " + topic + ", format: velocities}\n"); });
  };
  EXPECT_EQ(with("text.bag"), dir.path("text.bag") + ": is not a ROS bag: neither a ROS 1 bag (#ROSBAG V2.0), a ROS 2 SQLite file nor an MCAP file");
  EXPECT_EQ(with("cut.bag").rfind(dir.path("cut.bag") + ": is not a well-formed ROS 1 bag: at byte ", 0), 0u) << with("cut.bag");
  EXPECT_EQ(with("field.bag"), dir.path("field.bag") + ": is not a well-formed ROS 1 bag: at byte 21, a header field runs past its header");
  EXPECT_EQ(with("none.bag"), dir.path("none.bag") + ": cannot open file: No such file or directory");
  EXPECT_EQ(with("ok.bag", "/odometry"), dir.path("c.yaml") + ":3:32: odometry.topic: " + dir.path("ok.bag") +
                                             " has no topic /odometry; its topics: /nan (nav_msgs/Odometry), /note (std_msgs/String), /odom "
                                             "(nav_msgs/Odometry), /twist_only (nav_msgs/Odometry)");
  EXPECT_EQ(with("ok.bag", "/note"), dir.path("c.yaml") + ":3:32: odometry.topic: /note is std_msgs/String; odometry comes "
                                                          "from nav_msgs/Odometry or sensor_msgs/JointState");
  EXPECT_EQ(error_of([&] { logs_of(dir, "n.yaml", "odometry: {bag: ok.bag, topic: /odom, format: velocities}\ntruth: {bag: ok.bag, topic: /note}\n"); }),
            dir.path("n.yaml") + ":4:8: truth.topic: /note is std_msgs/String; truth comes from geometry_msgs/PoseStamped, "
                                 "nav_msgs/Odometry or tf");
  EXPECT_EQ(with("ok.bag", "/nan"), dir.path("ok.bag") + ": topic /nan, message 2: a value is not a finite number (NaN or infinite)");
  // An orientation that is not a rotation is refused where it is used, and only there.
  EXPECT_EQ(logs_of(dir, "t.yaml", "odometry: {bag: ok.bag, topic: /twist_only, format: velocities}\n").odometry.increments.size(), 3u);
  EXPECT_EQ(error_of([&] { logs_of(dir, "p.yaml", "odometry: {bag: ok.bag, topic: /twist_only, format: increments}\n"); }),
            dir.path("ok.bag") + ": topic /twist_only, message 1: its orientation is not a unit quaternion (norm 0)");
  EXPECT_EQ(error_of([&] { logs_of(dir, "b.yaml", "odometry: {bag: ok.bag, file: x.txt, topic: /odom, format: velocities}\n"); }),
            dir.path("b.yaml") + ":3:17: odometry.bag and file both given: a log comes from one");
}

// ROS 2: a rosbag2 SQLite file written here in its own schema, messages in CDR.
class Ros2BagWriter {
 public:
  explicit Ros2BagWriter(const std::string& path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK);
    exec("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, serialization_format TEXT NOT "
         "NULL, offered_qos_profiles TEXT NOT NULL);"
         "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
  }
  ~Ros2BagWriter() { sqlite3_close(db_); }
  void topic(int id, const std::string& name, const std::string& type) {
    exec("INSERT INTO topics VALUES(" + std::to_string(id) + ", '" + name + "', '" + type + "', 'cdr', '')");
  }
  void message(int topic_id, std::int64_t receive_ns, const std::vector<char>& data) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &s, nullptr);
    sqlite3_bind_int(s, 1, topic_id);
    sqlite3_bind_int64(s, 2, receive_ns);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
  }

 private:
  void exec(const std::string& sql) { EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql; }
  sqlite3* db_ = nullptr;
};

// The same CDR messages into a rosbag2 SQLite file and into MCAP files (the
// ros2 profile), one for each chunk compression and one without a summary.
class Ros2Twins {
 public:
  Ros2Twins(const std::string& db3, const std::vector<std::pair<std::string, McapWriterOptions>>& mcaps) : sqlite_(db3) {
    for (const auto& [path, options] : mcaps) mcaps_.push_back(std::make_unique<McapWriter>(path, options));
  }
  void topic(int id, const std::string& name, const std::string& type) {
    sqlite_.topic(id, name, type);
    for (auto& m : mcaps_) {
      const std::uint16_t schema = m->add_schema(type, "ros2msg", "# " + type);
      EXPECT_EQ(m->add_channel(name, "cdr", schema), id);
    }
  }
  void message(int topic_id, std::int64_t receive_ns, const std::vector<char>& data) {
    sqlite_.message(topic_id, receive_ns, data);
    for (auto& m : mcaps_) {
      m->write(static_cast<std::uint16_t>(topic_id), static_cast<std::uint64_t>(receive_ns), static_cast<std::uint64_t>(receive_ns),
               reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    }
  }
  void close() {
    for (auto& m : mcaps_) m->close();
  }

 private:
  Ros2BagWriter sqlite_;
  std::vector<std::unique_ptr<McapWriter>> mcaps_;
};

// Builds one CDR message: the encapsulation, then the fields in order.
class Cdr2 {
 public:
  Cdr2() : storage_(4096), buffer_(storage_.data(), storage_.size()), cdr_(buffer_, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                                                             eprosima::fastcdr::Cdr::DDS_CDR) {
    cdr_.serialize_encapsulation();
  }
  template <typename T>
  Cdr2& operator<<(const T& value) {
    cdr_ << value;
    return *this;
  }
  Cdr2& header(double t_s, const std::string& frame) {
    const std::int64_t ns = ns_from_seconds(t_s);
    return *this << static_cast<std::int32_t>(ns / 1'000'000'000) << static_cast<std::uint32_t>(ns % 1'000'000'000) << frame;
  }
  Cdr2& doubles(std::initializer_list<double> values) {
    for (double v : values) cdr_ << v;
    return *this;
  }
  std::vector<char> bytes() { return {storage_.begin(), storage_.begin() + static_cast<long>(cdr_.getSerializedDataLength())}; }

 private:
  std::vector<char> storage_;
  eprosima::fastcdr::FastBuffer buffer_;
  eprosima::fastcdr::Cdr cdr_;
};

// A ROS 2 Odometry's pose covariance and a PoseWithCovarianceStamped's, as
// `driftlab score` reads them: the x, y and yaw entries of the 6×6 block, a
// first entry of -1 meaning unknown.
TEST(Ros2Bag, PoseCovariancesAreReadFromOdometryAndPoseWithCovariance) {
  TempDir dir;
  {
    Ros2BagWriter bag(dir.path("c.db3"));
    bag.topic(1, "/odom", "nav_msgs/msg/Odometry");
    bag.topic(2, "/amcl_pose", "geometry_msgs/msg/PoseWithCovarianceStamped");
    bag.topic(3, "/unknown", "nav_msgs/msg/Odometry");
    for (int i = 0; i < 3; ++i) {
      const double t = 0.1 * i;
      std::vector<double> covariance(36, 0.0);
      covariance[0] = 0.01 * (i + 1), covariance[1] = covariance[6] = 0.001, covariance[7] = 0.02;
      covariance[5] = covariance[30] = 0.003, covariance[35] = 0.04;
      covariance[14] = 99.0;  // z: not the plane's
      for (const int topic : {1, 3}) {
        Cdr2 odom;
        odom.header(t, "odom") << std::string("base_link");
        odom.doubles({0.1 * i, 0, 0, 0, 0, 0, 1});
        for (int c = 0; c < 36; ++c) odom << (topic == 3 && c == 0 ? -1.0 : covariance[static_cast<std::size_t>(c)]);
        odom.doubles({0, 0, 0, 0, 0, 0});
        for (int c = 0; c < 36; ++c) odom << 0.0;
        bag.message(topic, ns_from_seconds(10 + t), odom.bytes());
      }
      Cdr2 pose;
      pose.header(t, "map").doubles({1.0, 0.1 * i, 0, 0, 0, 0, 1});
      for (const double c : covariance) pose << c;
      bag.message(2, ns_from_seconds(10 + t), pose.bytes());
    }
  }
  for (const char* topic : {"/odom", "/amcl_pose"}) {
    const TrajectoryFile file = read_bag_trajectory(dir.path("c.db3"), topic);
    ASSERT_EQ(file.covariances.size(), 3u) << topic;
    const Eigen::Matrix3d& c = file.covariances[2];
    EXPECT_EQ(c(0, 0), 0.03) << topic;
    EXPECT_EQ(c(0, 1), 0.001) << topic;
    EXPECT_EQ(c(1, 1), 0.02) << topic;
    EXPECT_EQ(c(0, 2), 0.003) << topic;
    EXPECT_EQ(c(2, 2), 0.04) << topic;
    EXPECT_EQ(file.poses[2].t_s, 0.2) << topic;
  }
  EXPECT_TRUE(read_bag_trajectory(dir.path("c.db3"), "/unknown").covariances.empty());
}

// The messages of the ROS 2 tests, in CDR: into a rosbag2 SQLite folder b/
// and MCAP twins, one for each chunk compression, one unindexed (to be
// scanned) and a rosbag2 folder f/ of MCAP storage.
void write_ros2_bags(const TempDir& dir) {
  std::filesystem::create_directories(dir.path("b"));
  std::filesystem::create_directories(dir.path("f"));
  McapWriterOptions none, zstd, lz4, unindexed;
  none.compression = "", lz4.compression = "lz4", unindexed.summary = false;
  zstd.chunk_bytes = 600;  // several chunks, some a message or two
  const std::vector<std::pair<std::string, McapWriterOptions>> mcaps = {
      {dir.path("none.mcap"), none}, {dir.path("zstd.mcap"), zstd}, {dir.path("lz4.mcap"), lz4},
      {dir.path("unindexed.mcap"), unindexed}, {dir.path("f/f_0.mcap"), zstd}};
  {
    Ros2Twins bag(dir.path("b/b_0.db3"), mcaps);
    bag.topic(1, "/odom", "nav_msgs/msg/Odometry");
    bag.topic(2, "/sonar", "sensor_msgs/msg/Range");
    bag.topic(3, "/truth", "geometry_msgs/msg/PoseStamped");
    bag.topic(4, "/tf", "tf2_msgs/msg/TFMessage");
    bag.topic(5, "/joint_states", "sensor_msgs/msg/JointState");
    for (int i = 0; i < 5; ++i) {
      const double t = 0.1 * i;
      Cdr2 odom;
      odom.header(t, "odom") << std::string("base_link");
      odom.doubles({0.1 * i, 0, 0, 0, 0, 0, 1});  // pose
      for (int c = 0; c < 36; ++c) odom << 0.0;
      odom.doubles({0.5, 0, 0, 0, 0, 0.25});  // twist
      for (int c = 0; c < 36; ++c) odom << 0.0;
      bag.message(1, ns_from_seconds(10 + t), odom.bytes());
      Cdr2 sonar;
      sonar.header(t, "sonar_2") << std::uint8_t{0} << 0.26f << 0.15f << 5.0f << static_cast<float>(1.0 + t);
      bag.message(2, ns_from_seconds(10 + t), sonar.bytes());
      Cdr2 truth;
      truth.header(t, "map").doubles({1.0 + t, 2.0, 0, 0, 0, std::sin(0.25), std::cos(0.25)});
      bag.message(3, ns_from_seconds(10 + t), truth.bytes());
      Cdr2 tf;
      tf << std::uint32_t{1};
      tf.header(t, "map") << std::string("base_link");
      tf.doubles({3.0, t, 0, 0, 0, 0, 1});
      bag.message(4, ns_from_seconds(10 + t), tf.bytes());
      Cdr2 joints;
      joints.header(t, "") << std::uint32_t{2} << std::string("left_wheel_joint") << std::string("right_wheel_joint");
      joints << std::uint32_t{2};
      joints.doubles({i * 2.0 * M_PI / 76600.0, -i * 2.0 * M_PI / 76600.0});
      joints << std::uint32_t{0} << std::uint32_t{0};
      bag.message(5, ns_from_seconds(10 + t), joints.bytes());
    }
    Cdr2 broken;
    broken << std::int32_t{1};  // a header cut short
    bag.topic(6, "/broken", "nav_msgs/msg/Odometry");
    bag.message(6, 1, broken.bytes());
    bag.message(6, 2, broken.bytes());
    bag.close();
  }
  dir.write("b/metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                               "  relative_file_paths: [b_0.db3]\n");
  dir.write("f/metadata.yaml", "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n"
                               "  relative_file_paths: [f_0.mcap]\n");
}

// The same messages from a rosbag2 SQLite file and from MCAP files, each
// chunk compression, indexed or scanned, alone or as a rosbag2 folder's.
TEST(Ros2Bag, AnMcapTwinGivesTheSameMessagesAsTheSqliteFile) {
  TempDir dir;
  write_ros2_bags(dir);
  for (const char* twin : {"none.mcap", "zstd.mcap", "lz4.mcap", "unindexed.mcap", "f"}) {
    const ReplayLogs a = logs_of(dir, "t.yaml", "bag: b\nodometry: {topic: /odom, format: velocities}\nsonar: {enabled: true}\ntruth: {topic: /truth}\n");
    const ReplayLogs m = logs_of(dir, "m.yaml", std::string("bag: ") + twin +
                                                    "\nodometry: {topic: /odom, format: velocities}\nsonar: {enabled: true}\ntruth: {topic: /truth}\n");
    ASSERT_EQ(m.odometry.increments.size(), a.odometry.increments.size()) << twin;
    for (std::size_t i = 0; i < a.odometry.increments.size(); ++i) {
      EXPECT_EQ(m.odometry.increments[i].t_s, a.odometry.increments[i].t_s) << twin;
      EXPECT_EQ(m.odometry.increments[i].increment.delta_s_m, a.odometry.increments[i].increment.delta_s_m) << twin;
    }
    ASSERT_EQ(m.sonar.size(), a.sonar.size()) << twin;
    EXPECT_EQ(m.sonar[3].reading.range_m, a.sonar[3].reading.range_m) << twin;
    ASSERT_EQ(m.truth.size(), a.truth.size()) << twin;
    EXPECT_EQ(m.truth[2].pose.theta_rad, a.truth[2].pose.theta_rad) << twin;
    const ReplayLogs ticks = logs_of(dir, "k.yaml", std::string("odometry: {bag: ") + twin + ", topic: /joint_states, format: ticks}\n"
                                                    "truth: {bag: " + twin + ", tf: {parent: map, child: base_link}}\n");
    EXPECT_EQ(ticks.odometry.ticks[3].right_ticks, -3) << twin;
    EXPECT_EQ(ticks.truth[3].pose.y_m, 0.30000000000000004) << twin;
  }
  EXPECT_EQ(error_of([&] { logs_of(dir, "c.yaml", "odometry: {bag: zstd.mcap, topic: /broken, format: velocities}\n"); }).rfind(
                dir.path("zstd.mcap") + ": topic /broken, message 1: does not decode as nav_msgs/Odometry: ", 0),
            0u);
}

// `ros2 bag record --compression-format zstd`: its files (FILE mode) or its
// messages (MESSAGE mode) compressed; read, they are the plain bag's.
std::vector<char> zstd_of(const std::vector<char>& bytes) {
  std::vector<char> out(ZSTD_compressBound(bytes.size()));
  out.resize(ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), 3));
  return out;
}

TEST(Ros2Bag, ZstdCompressedBagsGiveThePlainBagsMessages) {
  TempDir dir;
  write_ros2_bags(dir);
  const auto compressed_folder = [&](const std::string& name, const std::string& storage, const std::string& from,
                                     const std::string& file, const std::string& mode) {
    std::filesystem::create_directories(dir.path(name));
    std::ifstream in(dir.path(from), std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const std::vector<char> written = mode == "FILE" ? zstd_of(bytes) : bytes;
    std::ofstream(dir.path(name + "/" + file), std::ios::binary).write(written.data(), static_cast<std::streamsize>(written.size()));
    dir.write(name + "/metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: " + storage +
                                           "\n  compression_format: zstd\n  compression_mode: " + mode +
                                           "\n  relative_file_paths: [" + file + "]\n");
  };
  compressed_folder("fz", "sqlite3", "b/b_0.db3", "fz_0.db3.zstd", "FILE");
  compressed_folder("mz", "mcap", "f/f_0.mcap", "mz_0.mcap.zstd", "FILE");
  compressed_folder("pz", "sqlite3", "b/b_0.db3", "pz_0.db3", "MESSAGE");
  {
    // MESSAGE mode: each message's CDR a zstd frame of its own.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(dir.path("pz/pz_0.db3").c_str(), &db), SQLITE_OK);
    std::vector<std::pair<std::int64_t, std::vector<char>>> rows;
    sqlite3_stmt* select = nullptr;
    sqlite3_prepare_v2(db, "SELECT id, data FROM messages", -1, &select, nullptr);
    while (sqlite3_step(select) == SQLITE_ROW) {
      const char* data = static_cast<const char*>(sqlite3_column_blob(select, 1));
      rows.push_back({sqlite3_column_int64(select, 0), zstd_of({data, data + sqlite3_column_bytes(select, 1)})});
    }
    sqlite3_finalize(select);
    for (const auto& [id, data] : rows) {
      sqlite3_stmt* update = nullptr;
      sqlite3_prepare_v2(db, "UPDATE messages SET data = ? WHERE id = ?", -1, &update, nullptr);
      sqlite3_bind_blob(update, 1, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
      sqlite3_bind_int64(update, 2, id);
      EXPECT_EQ(sqlite3_step(update), SQLITE_DONE);
      sqlite3_finalize(update);
    }
    sqlite3_close(db);
  }
  const std::string body = "\nodometry: {topic: /odom, format: velocities}\nsonar: {enabled: true}\ntruth: {topic: /truth}\n";
  const ReplayLogs plain = logs_of(dir, "t.yaml", "bag: b" + body);
  for (const char* bag : {"fz", "mz", "pz"}) {
    const ReplayLogs z = logs_of(dir, "z.yaml", std::string("bag: ") + bag + body);
    ASSERT_EQ(z.odometry.increments.size(), plain.odometry.increments.size()) << bag;
    EXPECT_EQ(z.odometry.increments[4].increment.delta_theta_rad, plain.odometry.increments[4].increment.delta_theta_rad) << bag;
    ASSERT_EQ(z.sonar.size(), plain.sonar.size()) << bag;
    EXPECT_EQ(z.sonar[3].reading.range_m, plain.sonar[3].reading.range_m) << bag;
    ASSERT_EQ(z.truth.size(), plain.truth.size()) << bag;
    EXPECT_EQ(z.truth[2].pose.theta_rad, plain.truth[2].pose.theta_rad) << bag;
  }
  // A FILE-mode bag whose file is not zstd, and an unknown compression: one line each, naming the file.
  compressed_folder("nz", "sqlite3", "b/b_0.db3", "nz_0.db3.zstd", "MESSAGE");  // written plain, so not zstd
  dir.write("nz/metadata.yaml", "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  compression_format: zstd\n"
                                "  compression_mode: file\n  relative_file_paths: [nz_0.db3.zstd]\n");
  EXPECT_EQ(error_of([&] { logs_of(dir, "n.yaml", "bag: nz" + body); }).rfind(dir.path("nz/nz_0.db3.zstd") + ": does not decompress as zstd: ", 0), 0u)
      << error_of([&] { logs_of(dir, "n.yaml", "bag: nz" + body); });
  dir.write("nz/metadata.yaml", "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  compression_format: lz4\n"
                                "  compression_mode: FILE\n  relative_file_paths: [nz_0.db3.zstd]\n");
  EXPECT_EQ(error_of([&] { logs_of(dir, "n.yaml", "bag: nz" + body); }),
            dir.path("nz/metadata.yaml") + ":3:23: rosbag2_bagfile_information.compression_format is 'lz4': rosbag2 compresses with zstd only");
  // At the command line: exit 2, one line naming the file.
  const CommandResult r = run_driftlab("score " + dir.path("nz") + " " + dir.path("nz") + " --truth-topic /truth --topic /truth");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, dir.path("nz/metadata.yaml") +
                       ":3:23: rosbag2_bagfile_information.compression_format is 'lz4': rosbag2 compresses with zstd only\n");
}

// metadata.yaml's message counts (rosbag2 writes them) stand in for a count
// of every file; a bag holding more than they say is refused as it is read.
TEST(Ros2Bag, MetadataCountsAreTakenAndHeldToTheFiles) {
  TempDir dir;
  write_ros2_bags(dir);
  const auto counted = [&](int odom_messages) {
    std::string topics;
    for (const auto& [name, count] : std::vector<std::pair<std::string, int>>{
             {"/odom", odom_messages}, {"/sonar", 5}, {"/truth", 5}, {"/tf", 5}, {"/joint_states", 5}, {"/broken", 2}}) {
      topics += "    - topic_metadata: {name: " + name + ", type: x, serialization_format: cdr}\n      message_count: " +
                std::to_string(count) + "\n";
    }
    dir.write("b/metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                                 "  relative_file_paths: [b_0.db3]\n  topics_with_message_count:\n" + topics);
    return open_bag(dir.path("b"));
  };
  EXPECT_EQ(counted(5)->find("/odom")->messages, 5u);
  EXPECT_EQ(counted(5)->read("/odom").size(), 5u);
  EXPECT_EQ(counted(7)->find("/odom")->messages, 7u);  // fewer than said: read as they are
  EXPECT_EQ(counted(7)->read("/odom").size(), 5u);
  EXPECT_EQ(error_of([&] { counted(4)->read("/odom"); }),
            dir.path("b/metadata.yaml") + ": topic /odom: the bag holds more messages than its message_count, 4");
  dir.write("b/metadata.yaml", "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  relative_file_paths: [b_0.db3]\n"
                               "  topics_with_message_count:\n    - topic_metadata: {name: /odom}\n      message_count: -1\n");
  EXPECT_EQ(error_of([&] { open_bag(dir.path("b")); }).rfind(dir.path("b/metadata.yaml") + ":6:22: ", 0), 0u)
      << error_of([&] { open_bag(dir.path("b")); });
}

TEST(Ros2Bag, SqliteAndCdrGiveTheSameMessagesAsRos1) {
  TempDir dir;
  write_ros2_bags(dir);
  const ReplayLogs logs = logs_of(dir, "a.yaml", "bag: b\nodometry: {topic: /odom, format: velocities}\n"
                                                 "sonar: {enabled: true}\ntruth: {topic: /truth}\n");
  ASSERT_EQ(logs.odometry.increments.size(), 5u);
  EXPECT_EQ(logs.odometry.increments[4].t_s, 0.4);
  EXPECT_NEAR(logs.odometry.increments[4].increment.delta_s_m, 0.5 * 0.1, 1e-15);
  EXPECT_NEAR(logs.odometry.increments[4].increment.delta_theta_rad, 0.25 * 0.1, 1e-15);
  ASSERT_EQ(logs.sonar.size(), 5u);
  EXPECT_EQ(logs.sonar[3].reading.transducer, 2);
  EXPECT_EQ(logs.sonar[3].reading.range_m, static_cast<double>(1.3f));
  ASSERT_EQ(logs.truth.size(), 5u);
  EXPECT_EQ(logs.truth[2].pose.x_m, 1.2);
  EXPECT_EQ(logs.truth[2].pose.theta_rad, 0.5);  // 2·atan2(sin ¼, cos ¼), exactly
  const ReplayLogs other = logs_of(dir, "b.yaml", "odometry: {bag: b/b_0.db3, topic: /joint_states, format: ticks}\n"
                                                  "truth: {bag: b, tf: {parent: map, child: base_link}}\n");
  EXPECT_EQ(other.odometry.ticks[3].left_ticks, 3);
  EXPECT_EQ(other.odometry.ticks[3].right_ticks, -3);
  EXPECT_EQ(other.truth[3].pose.x_m, 3.0);
  EXPECT_EQ(other.truth[3].pose.y_m, 0.30000000000000004);  // the stamp's 0.1·3, as written
  EXPECT_EQ(error_of([&] { logs_of(dir, "c.yaml", "odometry: {bag: b, topic: /broken, format: velocities}\n"); }).rfind(
                dir.path("b/b_0.db3") + ": topic /broken, message 1: does not decode as nav_msgs/Odometry: ", 0),
            0u);
  // An MCAP folder is read (mcap_test.cpp); one whose file is missing says which, another storage is refused.
  dir.write("m/metadata.yaml", "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths: [m_0.mcap]\n");
  EXPECT_EQ(error_of([&] { logs_of(dir, "d.yaml", "odometry: {bag: m, topic: /odom, format: velocities}\n"); }),
            dir.path("m/m_0.mcap") + ": cannot open file: No such file or directory");
  dir.write("n/metadata.yaml", "rosbag2_bagfile_information:\n  storage_identifier: hdf5\n  relative_file_paths: [n_0.h5]\n");
  EXPECT_EQ(error_of([&] { logs_of(dir, "e.yaml", "odometry: {bag: n, topic: /odom, format: velocities}\n"); }),
            dir.path("n/metadata.yaml") + ":2:23: rosbag2_bagfile_information.storage_identifier is 'hdf5': driftlab reads ROS 2 "
                                          "bags stored as sqlite3 or mcap");
}

TEST(BagQuaternion, EveryHeadingReadsBackBitForBit) {
  int exact = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double yaw = -M_PI + 2.0 * M_PI * (i + 0.5) / n;
    exact += yaw_of(quaternion_of_yaw(yaw)) == yaw;
    EXPECT_NEAR(quaternion_of_yaw(yaw).norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(exact, n);
}

// A run's bag: the replay of replay_bag.yaml gives the run's hash, and a
// file that is not driftlab's bag is never overwritten.
TEST(RunBag, ReplaysToTheRunsHashAndNeverOverwritesAnotherFile) {
  TempDir dir;
  const CommandResult run = run_driftlab("run " + source_path("scenarios/corridor_tracking.yaml") +
                                         " --set duration_s=20 --bag " + dir.path("run.bag") + " --out " + dir.path("run"));
  ASSERT_EQ(run.exit_code, 1) << run.out;  // 20 s is too short for the dead reckoning's lower bound on its error
  const CommandResult replay = run_driftlab("replay " + dir.path("run/replay_bag.yaml") + " --out " + dir.path("replay"));
  ASSERT_EQ(replay.exit_code, 1) << replay.out;
  const std::string hash = run.out.substr(run.out.find("hash "), 21);
  EXPECT_NE(replay.out.find(hash), std::string::npos) << run.out << replay.out;
  // Written again over its own bag; never over someone else's file.
  EXPECT_EQ(run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --bag " + dir.path("run.bag") + " --out " +
                         dir.path("again")).exit_code, 0);
  dir.write("mine.bag", "precious");
  const CommandResult refused = run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --bag " + dir.path("mine.bag") +
                                             " --out " + dir.path("refused"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find("exists and is not a bag driftlab wrote"), std::string::npos) << refused.out;
  EXPECT_EQ(read_file(dir.path("mine.bag")), "precious");
}

// A disk that fills while the bag is written (here a 64 KB limit on the
// size of any file, RLIMIT_FSIZE, with SIGXFSZ ignored so that a write fails
// as on a full disk): one line naming the bag, exit 2, and nothing left
// behind, neither the bag nor its partial file nor the run folder. rosbag
// threw from its destructor on it (std::terminate, exit 134).
TEST(RunBag, ADiskThatFillsWhileTheBagIsWrittenIsAnErrorAndLeavesNothing) {
  for (const char* name : {"run.bag", "run.mcap", "ros2_folder"}) {
    TempDir dir;
    const std::string command = "bash -c 'trap \"\" XFSZ; ulimit -f 64; exec " + std::string(DRIFTLAB_EXE) + " run " +
                                source_path("scenarios/quickstart.yaml") + " --bag " + dir.path(name) + " --out " +
                                dir.path("run") + "' 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    const int status = ::pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status)) << name << ": " << out;
    EXPECT_EQ(WEXITSTATUS(status), 2) << name << ": " << out;
    EXPECT_NE(out.find("cannot write the bag " + dir.path(name)), std::string::npos) << name << ": " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << name << ": " << out;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) ADD_FAILURE() << name << " left " << entry.path();
  }
}

// The viewers' layouts in examples/viewers name only topics a driftlab bag
// of office_global holds (and the laser's /scan): they cannot drift from the bag.
TEST(RunBag, ViewerLayoutsNameTheBagsTopics) {
  TempDir dir;
  for (const char* bag : {"og.bag", "og.mcap"}) {
    const CommandResult run = run_driftlab("-q run " + source_path("scenarios/office_global.yaml") + " --set duration_s=3 --bag " +
                                           dir.path(bag) + " --out " + dir.path(std::string("out_") + bag));
    ASSERT_LE(run.exit_code, 1) << run.out;
  }
  const auto topics_of = [&](const char* bag) {
    std::set<std::string> topics{"/scan"};  // a laser run's (RunBag.ALaserRunsBagsReplayToItsHash)
    const auto reader = open_bag(dir.path(bag));  // held: a temporary's topics would dangle in the loop
    for (const BagTopic& t : reader->topics()) topics.insert(t.name);
    return topics;
  };
  const std::set<std::string> ros1 = topics_of("og.bag"), ros2 = topics_of("og.mcap");
  // rviz: every display's topic (ROS 2: Topic.Value; ROS 1: Topic, Marker Topic).
  const auto rviz_topics = [](const std::string& file) {
    std::vector<std::string> topics;
    const YAML::Node config = YAML::LoadFile(file);
    for (const YAML::Node& display : config["Visualization Manager"]["Displays"]) {
      for (const char* key : {"Topic", "Marker Topic"}) {
        const YAML::Node topic = display[key];
        if (topic && topic.IsMap()) topics.push_back(topic["Value"].as<std::string>());
        if (topic && topic.IsScalar()) topics.push_back(topic.as<std::string>());
      }
    }
    return topics;
  };
  const std::vector<std::string> in_ros2 = rviz_topics(source_path("examples/viewers/driftlab_ros2.rviz"));
  const std::vector<std::string> in_ros1 = rviz_topics(source_path("examples/viewers/driftlab_ros1.rviz"));
  EXPECT_EQ(in_ros2.size(), 6u);  // map, truth, two estimates, sonar, scan
  EXPECT_EQ(in_ros1.size(), 7u);  // and the outline
  for (const std::string& t : in_ros2) EXPECT_TRUE(ros2.count(t)) << "driftlab_ros2.rviz names " << t;
  for (const std::string& t : in_ros1) EXPECT_TRUE(ros1.count(t)) << "driftlab_ros1.rviz names " << t;
  // Foxglove: the 3-D panel's topics and the plot's message paths.
  const JsonValue layout = read_json_file(source_path("examples/viewers/driftlab_foxglove_layout.json"));
  std::size_t named = 0;
  for (const auto& [id, panel] : layout["configById"].items()) {
    if (panel.contains("topics")) {
      for (const auto& [topic, settings] : panel["topics"].items()) {
        (void)settings;
        ++named;
        EXPECT_TRUE(ros2.count(topic)) << id << " names " << topic;
      }
    }
    if (panel.contains("paths")) {
      for (const JsonValue& path : panel["paths"]) {
        const std::string value = path["value"].get<std::string>();
        ++named;
        EXPECT_TRUE(ros2.count(value.substr(0, value.find('.')))) << id << " plots " << value;
      }
    }
  }
  EXPECT_GE(named, 10u);
}

// A laser run's bag holds its scans and their kinds: each format replays to the run's hash.
TEST(RunBag, ALaserRunsBagsReplayToItsHash) {
  TempDir dir;
  for (const char* bag : {"laser.bag", "laser.mcap", "laser2"}) {
    const std::string out = dir.path(std::string("out_") + bag);
    const CommandResult run = run_driftlab("run " + source_path("scenarios/corridor_tracking_laser.yaml") + " --set duration_s=8 --bag " +
                                           dir.path(bag) + " --out " + out);
    ASSERT_NE(run.out.find("hash "), std::string::npos) << run.out;
    const std::string hash = run.out.substr(run.out.find("hash "), 21);
    const CommandResult replay = run_driftlab("replay " + out + "/replay_bag.yaml --out " + out + "_replay");
    EXPECT_NE(replay.out.find(hash), std::string::npos) << bag << ": " << run.out << replay.out;
    EXPECT_EQ(replay.exit_code, run.exit_code) << bag;
  }
  const auto reader = open_bag(dir.path("laser.mcap"));
  EXPECT_EQ(reader->find("/scan")->messages, reader->find("/driftlab/laser_kind")->messages);
  EXPECT_GT(reader->find("/scan")->messages, 10u);
}

// A run written as ROS 2 bags, an MCAP file and a rosbag2 SQLite folder:
// each replays to the run's hash and scores as its ROS 1 bag does, exactly;
// /map is an OccupancyGrid; a folder of the user's is never replaced.
TEST(RunBag, Ros2BagsReplayToTheRunsHashAndScoreAsTheRos1Bag) {
  TempDir dir;
  const std::string scenario = source_path("scenarios/quickstart.yaml") + " --set duration_s=20";
  std::string hash;
  std::vector<JsonValue> scores;
  for (const char* bag : {"run.bag", "run.mcap", "run2"}) {
    const std::string out = dir.path(std::string("out_") + bag);
    const CommandResult run = run_driftlab("run " + scenario + " --bag " + dir.path(bag) + " --out " + out);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    if (hash.empty()) hash = run.out.substr(run.out.find("hash "), 21);
    const CommandResult replay = run_driftlab("replay " + out + "/replay_bag.yaml --out " + out + "_replay");
    EXPECT_EQ(replay.exit_code, 0) << bag << ": " << replay.out;
    EXPECT_NE(replay.out.find(hash), std::string::npos) << bag << ": " << replay.out;
    const CommandResult scored = run_driftlab("--json score " + dir.path(bag));
    ASSERT_EQ(scored.exit_code, 0) << bag << ": " << scored.out;
    scores.push_back(JsonValue::parse(scored.out)["scores"]);
  }
  for (std::size_t i = 1; i < scores.size(); ++i) {
    ASSERT_EQ(scores[i].size(), scores[0].size());
    for (std::size_t e = 0; e < scores[0].size(); ++e) EXPECT_EQ(scores[i][e]["metrics"], scores[0][e]["metrics"]) << i;
  }
  for (const char* bag : {"run.bag", "run.mcap", "run2"}) {
    const auto reader = open_bag(dir.path(bag));
    ASSERT_NE(reader->find("/map"), nullptr) << bag;
    EXPECT_EQ(reader->find("/map")->type, "nav_msgs/OccupancyGrid") << bag;
    EXPECT_EQ(reader->find("/joint_states")->messages, 2001u) << bag;
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path("run2/metadata.yaml")));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path("run2/run2_0.db3")));
  // Each topic's offered QoS, in metadata.yaml and the topics table alike: the
  // map, static transforms and scenario latched, the rest reliable and volatile.
  std::map<std::string, std::string> in_table;
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open_v2(dir.path("run2/run2_0.db3").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* select = nullptr;
    sqlite3_prepare_v2(db, "SELECT name, offered_qos_profiles FROM topics", -1, &select, nullptr);
    while (sqlite3_step(select) == SQLITE_ROW) {
      in_table[reinterpret_cast<const char*>(sqlite3_column_text(select, 0))] = reinterpret_cast<const char*>(sqlite3_column_text(select, 1));
    }
    sqlite3_finalize(select);
    sqlite3_close(db);
  }
  const YAML::Node metadata = YAML::LoadFile(dir.path("run2/metadata.yaml"));
  std::size_t checked = 0;
  for (const YAML::Node& topic : metadata["rosbag2_bagfile_information"]["topics_with_message_count"]) {
    const std::string name = topic["topic_metadata"]["name"].as<std::string>();
    const std::string qos = topic["topic_metadata"]["offered_qos_profiles"].as<std::string>();
    EXPECT_EQ(in_table.at(name), qos) << name;
    const YAML::Node profile = YAML::Load(qos)[0];
    const bool latched = name == "/map" || name == "/tf_static" || name == "/driftlab/scenario";
    EXPECT_EQ(profile["durability"].as<int>(), latched ? 1 : 2) << name;  // rmw: transient local, volatile
    EXPECT_EQ(profile["reliability"].as<int>(), 1) << name;              // reliable
    EXPECT_EQ(profile["depth"].as<int>(), latched ? 1 : 10) << name;
    ++checked;
  }
  EXPECT_EQ(checked, in_table.size());
  // The folder again, over itself; never over a folder that holds a file of the user's.
  EXPECT_EQ(run_driftlab("run " + scenario + " --bag " + dir.path("run2") + " --out " + dir.path("again")).exit_code, 0);
  dir.write("run2/notes.txt", "mine");
  const CommandResult refused = run_driftlab("run " + scenario + " --bag " + dir.path("run2") + " --out " + dir.path("refused"));
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_EQ(read_file(dir.path("run2/notes.txt")), "mine");
  const CommandResult db3 = run_driftlab("run " + scenario + " --bag " + dir.path("x.db3") + " --out " + dir.path("db3"));
  EXPECT_EQ(db3.exit_code, 2) << db3.out;
  EXPECT_NE(db3.out.find("a bag is NAME.bag (ROS 1), NAME.mcap (ROS 2, MCAP) or a folder NAME"), std::string::npos) << db3.out;
}

}  // namespace
}  // namespace driftlab
