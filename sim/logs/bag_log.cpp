// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/bag_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "sim/config/clock_ns.h"
#include "sim/logs/log_text.h"

namespace driftlab {

namespace {

double stamp_s(const BagStamp& stamp, bool receive) { return seconds_from_ns(receive ? stamp.receive_ns : stamp.header_ns); }

// "/odom (nav_msgs/Odometry), /sonar (sensor_msgs/Range)": what the bag has, for an error.
std::string topic_list(const BagReader& bag) {
  std::string text;
  std::size_t listed = 0;
  for (const BagTopic& topic : bag.topics()) {
    if (listed++ == 20) return text + ", ...";
    text += (text.empty() ? "" : ", ") + topic.name + " (" + topic.type + ")";
  }
  return text.empty() ? "none" : text;
}

const BagTopic& topic_of(const BagReader& bag, const std::string& name, const SourcePosition& where, const std::string& field) {
  const BagTopic* topic = bag.find(name);
  if (!topic) throw ConfigError(where, field + ": " + bag.path() + " has no topic " + name + "; its topics: " + topic_list(bag));
  return *topic;
}

// Header stamps that were never set (all zero) would make one instant of the
// whole log: seen message by message, then checked.
class StampCheck {
 public:
  StampCheck(bool receive, const BagReader& bag, std::string topic) : receive_(receive), bag_(bag), topic_(std::move(topic)) {}
  void see(const BagStamp& stamp) {
    ++messages_;
    any_set_ = any_set_ || stamp.header_ns != 0;
  }
  void check() const {
    if (receive_ || messages_ < 2 || any_set_) return;
    throw ConfigError({bag_.path(), 0, 0}, "topic " + topic_ + ": every header stamp is zero; give `stamps: receive` to use the bag's receive times");
  }

 private:
  bool receive_;
  const BagReader& bag_;
  std::string topic_;
  std::size_t messages_ = 0;
  bool any_set_ = false;
};

// A message's values must be finite numbers, as a text log's fields must, and
// an orientation that is used a rotation (a unit quaternion, within the
// slack a text log's TUM reader allows).
// `source`: "topic /odom", or "tf map -> base_link" (whose records are its transforms).
void check_records(const std::vector<LogRecord>& records, const BagReader& bag, const std::string& source) {
  for (const LogRecord& record : records) {
    for (double value : record.values) {
      if (!std::isfinite(value)) {
        throw ConfigError({bag.path(), 0, 0}, source + ", message " + std::to_string(record.line) +
                                                  ": a value is not a finite number (NaN or infinite)");
      }
    }
  }
}

// `where`: "topic /odom, message 17", or the transform's frames.
double checked_yaw(const Eigen::Quaterniond& q, const BagReader& bag, const std::string& where) {
  const double norm = q.norm();
  if (!(norm > 0.5 && norm < 1.5)) {
    throw ConfigError({bag.path(), 0, 0}, where + ": its orientation is not a unit quaternion (norm " + shortest_text(norm) + ")");
  }
  return yaw_of(q);
}

std::string message_name(const std::string& topic, int index) { return "topic " + topic + ", message " + std::to_string(index); }

}  // namespace

double yaw_of(const Eigen::Quaterniond& q) {
  if (q.x() == 0.0 && q.y() == 0.0) return wrap_angle(2.0 * std::atan2(q.z(), q.w()));
  const Eigen::Quaterniond n = q.normalized();
  return std::atan2(2.0 * (n.w() * n.z() + n.x() * n.y()), 1.0 - 2.0 * (n.y() * n.y() + n.z() * n.z()));
}

std::vector<LogRecord> bag_odometry_records(BagReader& bag, const BagOdometrySource& source, const EstimationSetup& setup,
                                            OdometryLogFormat* format) {
  const BagTopic& topic = topic_of(bag, source.topic, source.topic_where, "odometry.topic");
  std::vector<LogRecord> records;
  if (topic.type == "nav_msgs/Odometry") {
    if (*format == OdometryLogFormat::kTicks) {
      throw ConfigError(source.topic_where, "odometry.topic: " + source.topic +
                                                " is nav_msgs/Odometry, which gives velocities (its twist) or increments "
                                                "(its pose); ticks come from a sensor_msgs/JointState topic");
    }
    StampCheck stamps(source.receive_stamps, bag, source.topic);
    records.reserve(topic.messages);
    const bool from_pose = *format != OdometryLogFormat::kVelocities;
    int index = 0;
    bag.for_each(source.topic, [&](BagMessage& m) {
      const OdometryMessage& o = std::get<OdometryMessage>(m);
      stamps.see(o.stamp);
      const double t = stamp_s(o.stamp, source.receive_stamps);
      if (from_pose) {
        ++index;
        records.push_back({index, {t, o.pose.position.x(), o.pose.position.y(),
                                   checked_yaw(o.pose.orientation, bag, message_name(source.topic, index))}});
      } else {
        records.push_back({++index, {t, o.linear_m_s.x(), o.angular_rad_s.z()}});
      }
    });
    stamps.check();
    if (from_pose) *format = OdometryLogFormat::kPoses;
  } else if (topic.type == "sensor_msgs/JointState") {
    if (*format != OdometryLogFormat::kTicks) {
      throw ConfigError(source.topic_where, "odometry.topic: " + source.topic +
                                                " is sensor_msgs/JointState, whose wheel positions give ticks (format: ticks)");
    }
    const std::vector<std::string> joints =
        source.joints.empty() ? std::vector<std::string>{setup.robot.left_wheel.joint_name, setup.robot.right_wheel.joint_name}
                              : source.joints;
    const double ticks_per_rad =
        source.positions_in_ticks ? 1.0 : setup.robot.nominal_geometry().ticks_per_wheel_rev / (2.0 * M_PI);
    StampCheck stamps(source.receive_stamps, bag, source.topic);
    records.reserve(topic.messages);
    int index = 0;
    bag.for_each(source.topic, [&](BagMessage& m) {
      const JointStateMessage& j = std::get<JointStateMessage>(m);
      stamps.see(j.stamp);
      ++index;
      LogRecord record{index, {stamp_s(j.stamp, source.receive_stamps), 0.0, 0.0}};
      for (int wheel = 0; wheel < 2; ++wheel) {
        std::size_t at = 0;
        while (at < j.names.size() && j.names[at] != joints[wheel]) ++at;
        const std::string where = "topic " + source.topic + ", message " + std::to_string(index) + ": ";
        if (at == j.names.size()) throw ConfigError({bag.path(), 0, 0}, where + "has no joint " + joints[wheel]);
        if (at >= j.positions.size()) throw ConfigError({bag.path(), 0, 0}, where + "has no position for joint " + joints[wheel]);
        const double ticks = j.positions[at] * ticks_per_rad;
        if (!(std::abs(ticks) <= 9.0e15)) throw ConfigError({bag.path(), 0, 0}, where + joints[wheel] + "'s position is not a tick count driftlab can hold");
        // Positions in radians are whole ticks times 2π/N: rounding recovers the count.
        record.values[1 + wheel] = source.positions_in_ticks ? ticks : static_cast<double>(std::llround(ticks));
      }
      records.push_back(std::move(record));
    });
    stamps.check();
  } else {
    throw ConfigError(source.topic_where, "odometry.topic: " + source.topic + " is " + topic.type +
                                              "; odometry comes from nav_msgs/Odometry or sensor_msgs/JointState");
  }
  check_records(records, bag, "topic " + source.topic);
  return records;
}

std::vector<LogRecord> bag_sonar_records(BagReader& bag, const BagSonarSource& source, const EstimationSetup& setup) {
  std::vector<std::string> topics = source.topics;
  if (topics.empty()) {
    for (const BagTopic& topic : bag.topics()) {
      if (topic.type == "sensor_msgs/Range") topics.push_back(topic.name);
    }
    if (topics.empty()) throw ConfigError(source.where, "sonar: " + bag.path() + " has no sensor_msgs/Range topic; its topics: " + topic_list(bag));
  }
  std::map<std::string, int> transducers = source.transducers;
  if (transducers.empty()) {
    for (std::size_t i = 0; i < setup.robot.sonars.size(); ++i) transducers[setup.robot.sonars[i].link_name] = static_cast<int>(i);
  }
  const double model_max_m = setup.sonar.model.max_range_m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<LogRecord> records;
  for (const std::string& name : topics) {
    const BagTopic& topic = topic_of(bag, name, source.where, "sonar.topics");
    if (topic.type != "sensor_msgs/Range") throw ConfigError(source.where, "sonar.topics: " + name + " is " + topic.type + ", not sensor_msgs/Range");
    StampCheck stamps(source.receive_stamps, bag, name);
    int index = 0;
    bag.for_each(name, [&](BagMessage& m) {
      const RangeMessage& r = std::get<RangeMessage>(m);
      stamps.see(r.stamp);
      ++index;
      const std::string where = "topic " + name + ", message " + std::to_string(index) + ": ";
      const auto transducer = transducers.find(r.frame_id);
      if (transducer == transducers.end()) {
        std::string known;
        for (const auto& [frame, i] : transducers) known += (known.empty() ? "" : ", ") + frame;
        throw ConfigError({bag.path(), 0, 0}, where + "frame_id '" + r.frame_id + "' is none of the robot's sonars (" + known +
                                                  "); map it with sonar.transducers");
      }
      if (std::isnan(r.range_m)) throw ConfigError({bag.path(), 0, 0}, where + "range is NaN");
      double range_m = r.range_m;
      bool max_range = false;
      if (range_m == -std::numeric_limits<double>::infinity()) {
        range_m = r.min_range_m;  // REP 117: an object too close to measure
      } else if (!(range_m < std::min(r.max_range_m, model_max_m))) {
        max_range = true;  // REP 117's +Inf, or at or past the maximum
        if (std::isinf(range_m)) range_m = model_max_m;
      }
      records.push_back({index, {stamp_s(r.stamp, source.receive_stamps), static_cast<double>(transducer->second), range_m,
                                 max_range ? 1.0 : 0.0, nan}});
    });
    stamps.check();
  }
  if (!source.kind_topic.empty()) {
    const BagTopic& topic = topic_of(bag, source.kind_topic, source.where, "sonar.kind_topic");
    if (topic.type != "std_msgs/UInt8") throw ConfigError(source.where, "sonar.kind_topic: " + source.kind_topic + " is " + topic.type + ", not std_msgs/UInt8");
    if (topics.size() != 1) throw ConfigError(source.where, "sonar.kind_topic: pairs its kinds with the readings of one Range topic, not " + std::to_string(topics.size()));
    const std::vector<BagMessage> kinds = bag.read(source.kind_topic);
    if (kinds.size() != records.size()) {
      throw ConfigError(source.where, "sonar.kind_topic: " + source.kind_topic + " holds " + std::to_string(kinds.size()) +
                                          " kinds for " + std::to_string(records.size()) + " readings");
    }
    for (std::size_t i = 0; i < kinds.size(); ++i) records[i].values[4] = std::get<UInt8Message>(kinds[i]).value;
  }
  return records;
}

std::vector<LaserScanRecord> bag_laser_records(BagReader& bag, const BagLaserSource& source, const EstimationSetup& setup) {
  if (!setup.robot.laser) throw ConfigError(source.where, "laser: a bag's scans, but the robot's URDF has no <laser>");
  const BagTopic& topic = topic_of(bag, source.topic, source.where, "laser.topic");
  if (topic.type != "sensor_msgs/LaserScan") {
    throw ConfigError(source.where, "laser.topic: " + source.topic + " is " + topic.type + ", not sensor_msgs/LaserScan");
  }
  StampCheck stamps(source.receive_stamps, bag, source.topic);
  const auto beams = static_cast<std::size_t>(setup.robot.laser->beams);
  const double range_max = setup.robot.laser->range_max_m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<LaserScanRecord> scans;
  int index = 0;
  bag.for_each(source.topic, [&](BagMessage& m) {
    const LaserScanMessage& l = std::get<LaserScanMessage>(m);
    stamps.see(l.stamp);
    ++index;
    const std::string where = "topic " + source.topic + ", message " + std::to_string(index) + ": ";
    if (l.ranges_m.size() != beams) {
      throw ConfigError({bag.path(), 0, 0}, where + std::to_string(l.ranges_m.size()) + " beams, and the robot's laser has " +
                                                std::to_string(beams));
    }
    LaserScanRecord scan;
    scan.scan.t_s = stamp_s(l.stamp, source.receive_stamps);
    scan.scan.ranges_m.resize(beams);
    for (std::size_t b = 0; b < beams; ++b) {
      const float z = l.ranges_m[b];
      if (std::isnan(z) || z < 0.0f) throw ConfigError({bag.path(), 0, 0}, where + "beam " + std::to_string(b) + " is NaN or below 0");
      scan.scan.ranges_m[b] = static_cast<float>(std::min(static_cast<double>(z), range_max));  // +Inf: nothing returned
    }
    scan.X_map_laser = {nan, nan, nan};
    scans.push_back(std::move(scan));
  });
  stamps.check();
  if (!source.kind_topic.empty()) {
    const BagTopic& kinds_topic = topic_of(bag, source.kind_topic, source.where, "laser.kind_topic");
    if (kinds_topic.type != "std_msgs/UInt8MultiArray") {
      throw ConfigError(source.where, "laser.kind_topic: " + source.kind_topic + " is " + kinds_topic.type + ", not std_msgs/UInt8MultiArray");
    }
    const std::vector<BagMessage> kinds = bag.read(source.kind_topic);
    if (kinds.size() != scans.size()) {
      throw ConfigError(source.where, "laser.kind_topic: " + source.kind_topic + " holds " + std::to_string(kinds.size()) + " for " +
                                          std::to_string(scans.size()) + " scans");
    }
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const std::vector<std::uint8_t>& k = std::get<UInt8ArrayMessage>(kinds[i]).values;
      if (k.size() != beams || std::any_of(k.begin(), k.end(), [](std::uint8_t v) { return v > 3; })) {
        throw ConfigError({bag.path(), 0, 0}, "topic " + source.kind_topic + ", message " + std::to_string(i + 1) + ": " +
                                                  "must hold a kind from 0 to 3 for each of the laser's " + std::to_string(beams) + " beams");
      }
      for (const std::uint8_t v : k) scans[i].kinds.push_back(static_cast<LaserReturnKind>(v));
    }
  }
  std::stable_sort(scans.begin(), scans.end(),
                   [](const LaserScanRecord& a, const LaserScanRecord& b) { return a.scan.t_s < b.scan.t_s; });
  return scans;
}

// Long: a truth topic's messages or a tf chain's, static and moving
// transforms composed child to parent; the chain's parts share its lookups.
std::vector<LogRecord> bag_truth_records(BagReader& bag, const BagTruthSource& source) {
  std::vector<LogRecord> records;
  if (!source.topic.empty()) {
    const BagTopic& topic = topic_of(bag, source.topic, source.where, "truth.topic");
    if (topic.type != "geometry_msgs/PoseStamped" && topic.type != "nav_msgs/Odometry") {
      throw ConfigError(source.where, "truth.topic: " + source.topic + " is " + topic.type +
                                          "; truth comes from geometry_msgs/PoseStamped, nav_msgs/Odometry or tf");
    }
    StampCheck stamps(source.receive_stamps, bag, source.topic);
    records.reserve(topic.messages);
    int index = 0;
    const auto add = [&](const BagStamp& stamp, const BagPose& pose) {
      stamps.see(stamp);
      ++index;
      records.push_back({index, {stamp_s(stamp, source.receive_stamps), pose.position.x(), pose.position.y(),
                                 checked_yaw(pose.orientation, bag, message_name(source.topic, index))}});
    };
    const bool pose_stamped = topic.type == "geometry_msgs/PoseStamped";
    bag.for_each(source.topic, [&](BagMessage& m) {
      if (pose_stamped) add(std::get<PoseStampedMessage>(m).stamp, std::get<PoseStampedMessage>(m).pose);
      if (!pose_stamped) add(std::get<OdometryMessage>(m).stamp, std::get<OdometryMessage>(m).pose);
    });
    stamps.check();
    check_records(records, bag, "topic " + source.topic);
    return records;
  }

  // tf: each frame's parent and its transforms, static (/tf_static) or moving.
  struct Edge {
    std::string parent;
    bool is_static = true;
    std::vector<TransformMessage> transforms;
  };
  std::map<std::string, Edge> edges;
  bool any_topic = false;
  for (const std::string& name : source.tf_topics) {
    const BagTopic* topic = bag.find(name);
    if (!topic) continue;
    if (topic->type != "tf2_msgs/TFMessage") throw ConfigError(source.where, "truth.tf: " + name + " is " + topic->type + ", not tf2_msgs/TFMessage");
    any_topic = true;
    const bool is_static = name.find("static") != std::string::npos;
    bag.for_each(name, [&](BagMessage& m) {
      TransformMessage& t = std::get<TransformMessage>(m);
      Edge& edge = edges[t.child_frame];
      if (!edge.parent.empty() && edge.parent != t.parent_frame) {
        throw ConfigError({bag.path(), 0, 0}, "topic " + name + ": frame " + t.child_frame + " has two parents, " + edge.parent +
                                                  " and " + t.parent_frame + ": not a tf tree");
      }
      edge.parent = t.parent_frame;
      edge.is_static = edge.is_static && is_static;
      edge.transforms.push_back(std::move(t));
    });
  }
  if (!any_topic) throw ConfigError(source.where, "truth.tf: " + bag.path() + " has none of the tf topics; its topics: " + topic_list(bag));
  // The chain from the child up to the parent.
  std::vector<const Edge*> chain;  // child first
  std::string frame = source.tf_child, path = source.tf_child;
  std::set<std::string> seen;
  while (frame != source.tf_parent) {
    const auto edge = edges.find(frame);
    if (edge == edges.end() || !seen.insert(frame).second) {
      throw ConfigError(source.where, "truth.tf: frame " + source.tf_child + " does not resolve to " + source.tf_parent + ": " + path +
                                          (edge == edges.end() ? " has no parent in the bag's tf" : " is a cycle"));
    }
    chain.push_back(&edge->second);
    frame = edge->second.parent;
    path += " -> " + frame;
  }
  if (chain.empty()) throw ConfigError(source.where, "truth.tf: parent and child are the same frame");
  std::size_t moving = chain.size();
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (!chain[i]->is_static) {
      if (moving != chain.size()) {
        throw ConfigError(source.where, "truth.tf: " + path + " has more than one moving transform; driftlab composes one "
                                        "moving transform with static ones");
      }
      moving = i;
    }
  }
  if (moving == chain.size()) throw ConfigError(source.where, "truth.tf: every transform of " + path + " is static: no motion to score against");
  const auto isometry = [](const BagPose& p) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = p.orientation.normalized().toRotationMatrix();
    x.translation() = p.position;
    return x;
  };
  // X_parent_child = (static transforms above) · moving · (static ones below).
  Eigen::Isometry3d above = Eigen::Isometry3d::Identity(), below = Eigen::Isometry3d::Identity();
  for (std::size_t i = chain.size(); i-- > moving + 1;) above = above * isometry(chain[i]->transforms.back().transform);
  for (std::size_t i = moving; i-- > 0;) below = below * isometry(chain[i]->transforms.back().transform);
  const bool alone = chain.size() == 1;
  for (const Edge* edge : chain) {
    for (const TransformMessage& t : edge->transforms) {
      checked_yaw(t.transform.orientation, bag, "tf " + t.parent_frame + " -> " + t.child_frame);
    }
  }
  int index = 0;
  for (const TransformMessage& t : chain[moving]->transforms) {
    const double stamp = stamp_s(t.stamp, source.receive_stamps);
    if (alone) {  // the transform itself, bit for bit
      records.push_back({++index, {stamp, t.transform.position.x(), t.transform.position.y(), yaw_of(t.transform.orientation)}});
      continue;
    }
    const Eigen::Isometry3d x = above * isometry(t.transform) * below;
    records.push_back({++index, {stamp, x.translation().x(), x.translation().y(), yaw_of(Eigen::Quaterniond(x.linear()))}});
  }
  check_records(records, bag, "tf " + source.tf_parent + " -> " + source.tf_child);
  return records;
}

}  // namespace driftlab
