// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros2_message_encode.h"

#include <map>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace driftlab {

namespace {

// One CDR message as rosbag2 stores it: the encapsulation (plain CDR,
// little endian), then each field aligned to its size (at most 8) from the
// end of the encapsulation; a string is its length with the terminating
// NUL, its bytes and the NUL; a sequence its count, then its elements.
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  CdrWriter& operator<<(T value) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);  // little endian, as every machine driftlab runs on
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  CdrWriter& text(const std::string& s) {
    *this << static_cast<std::uint32_t>(s.size() + 1);
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  CdrWriter& time(const ros::Time& t) { return *this << static_cast<std::int32_t>(t.sec) << static_cast<std::uint32_t>(t.nsec); }
  CdrWriter& header(const std_msgs::Header& h) { return time(h.stamp).text(h.frame_id); }
  CdrWriter& quaternion(const geometry_msgs::Quaternion& q) { return *this << q.x << q.y << q.z << q.w; }
  CdrWriter& pose(const geometry_msgs::Pose& p) { return (*this << p.position.x << p.position.y << p.position.z).quaternion(p.orientation); }
  template <typename T>
  CdrWriter& sequence(const std::vector<T>& values) {
    *this << static_cast<std::uint32_t>(values.size());
    for (const T v : values) *this << v;
    return *this;
  }
  template <typename T, std::size_t N>
  CdrWriter& array(const boost::array<T, N>& values) {
    for (const T v : values) *this << v;
    return *this;
  }
  std::vector<std::uint8_t> bytes() && { return std::move(bytes_); }

 private:
  void align(std::size_t size) {
    while ((bytes_.size() - 4) % size != 0) bytes_.push_back(0);
  }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

std::vector<std::uint8_t> cdr_of(const std_msgs::String& m) { return std::move(CdrWriter().text(m.data)).bytes(); }

std::vector<std::uint8_t> cdr_of(const std_msgs::UInt8& m) { return std::move(CdrWriter() << m.data).bytes(); }

std::vector<std::uint8_t> cdr_of(const std_msgs::UInt8MultiArray& m) {
  CdrWriter w;
  w << static_cast<std::uint32_t>(m.layout.dim.size());
  for (const std_msgs::MultiArrayDimension& d : m.layout.dim) w.text(d.label) << d.size << d.stride;
  w << m.layout.data_offset;
  w.sequence(m.data);
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const rosgraph_msgs::Clock& m) { return std::move(CdrWriter().time(m.clock)).bytes(); }

std::vector<std::uint8_t> cdr_of(const tf2_msgs::TFMessage& m) {
  CdrWriter w;
  w << static_cast<std::uint32_t>(m.transforms.size());
  for (const geometry_msgs::TransformStamped& t : m.transforms) {
    w.header(t.header).text(t.child_frame_id);
    w << t.transform.translation.x << t.transform.translation.y << t.transform.translation.z;
    w.quaternion(t.transform.rotation);
  }
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const sensor_msgs::JointState& m) {
  CdrWriter w;
  w.header(m.header) << static_cast<std::uint32_t>(m.name.size());
  for (const std::string& name : m.name) w.text(name);
  w.sequence(m.position).sequence(m.velocity).sequence(m.effort);
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const geometry_msgs::PoseStamped& m) { return std::move(CdrWriter().header(m.header).pose(m.pose)).bytes(); }

std::vector<std::uint8_t> cdr_of(const nav_msgs::Odometry& m) {
  CdrWriter w;
  w.header(m.header).text(m.child_frame_id).pose(m.pose.pose).array(m.pose.covariance);
  const geometry_msgs::Twist& t = m.twist.twist;
  w << t.linear.x << t.linear.y << t.linear.z << t.angular.x << t.angular.y << t.angular.z;
  w.array(m.twist.covariance);
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const sensor_msgs::Range& m) {
  CdrWriter w;
  // variance last, as Iron and later define it (0: unknown, REP 145); Humble's
  // readers stop before it, so one layout serves both.
  w.header(m.header) << m.radiation_type << m.field_of_view << m.min_range << m.max_range << m.range << 0.0f;
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const sensor_msgs::LaserScan& m) {
  CdrWriter w;
  w.header(m.header) << m.angle_min << m.angle_max << m.angle_increment << m.time_increment << m.scan_time << m.range_min
                     << m.range_max;
  w.sequence(m.ranges).sequence(m.intensities);
  return std::move(w).bytes();
}

std::vector<std::uint8_t> cdr_of(const nav_msgs::OccupancyGrid& m) {
  CdrWriter w;
  w.header(m.header).time(m.info.map_load_time) << m.info.resolution << m.info.width << m.info.height;
  w.pose(m.info.origin).sequence(m.data);
  return std::move(w).bytes();
}

std::string ros2_type_name(const std::string& ros1_type) {
  const std::size_t slash = ros1_type.find('/');
  return slash == std::string::npos ? ros1_type : ros1_type.substr(0, slash) + "/msg/" + ros1_type.substr(slash + 1);
}

namespace {

struct Definition {
  const char* text;
  std::vector<const char*> uses;  // the types its fields name, in full
};

// The ROS 2 definitions (comments and constants' documentation left out).
const std::map<std::string, Definition>& definitions() {
  static const std::map<std::string, Definition> kDefinitions = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"std_msgs/UInt8", {"uint8 data\n", {}}},
      {"std_msgs/MultiArrayDimension", {"string label\nuint32 size\nuint32 stride\n", {}}},
      {"std_msgs/MultiArrayLayout", {"MultiArrayDimension[] dim\nuint32 data_offset\n", {"std_msgs/MultiArrayDimension"}}},
      {"std_msgs/UInt8MultiArray", {"MultiArrayLayout layout\nuint8[] data\n", {"std_msgs/MultiArrayLayout"}}},
      {"rosgraph_msgs/Clock", {"builtin_interfaces/Time clock\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Pose", {"Point position\nQuaternion orientation\n", {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/Transform", {"Vector3 translation\nQuaternion rotation\n", {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\nTransform transform\n", {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"tf2_msgs/TFMessage", {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"sensor_msgs/JointState",
       {"std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n", {"std_msgs/Header"}}},
      {"geometry_msgs/PoseStamped", {"std_msgs/Header header\nPose pose\n", {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"geometry_msgs/PoseWithCovariance", {"Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist", {"Vector3 linear\nVector3 angular\n", {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance", {"Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"nav_msgs/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance", "geometry_msgs/TwistWithCovariance"}}},
      {"sensor_msgs/Range",
       {"uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\n"
        "float32 min_range\nfloat32 max_range\nfloat32 range\nfloat32 variance\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\nfloat32 time_increment\n"
        "float32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/Header"}}},
      {"nav_msgs/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
        {"builtin_interfaces/Time", "geometry_msgs/Pose"}}},
      {"nav_msgs/OccupancyGrid", {"std_msgs/Header header\nMapMetaData info\nint8[] data\n", {"std_msgs/Header", "nav_msgs/MapMetaData"}}},
  };
  return kDefinitions;
}

// The types `type` uses, each once, depth first.
void add_uses(const std::string& type, std::vector<std::string>* order, std::set<std::string>* seen) {
  for (const char* used : definitions().at(type).uses) {
    if (!seen->insert(used).second) continue;
    order->push_back(used);
    add_uses(used, order, seen);
  }
}

}  // namespace

std::string ros2_message_definition(const std::string& ros1_type) {
  const auto found = definitions().find(ros1_type);
  if (found == definitions().end()) throw std::invalid_argument("no ROS 2 definition of " + ros1_type + " here");
  std::string text = found->second.text;
  std::vector<std::string> order;
  std::set<std::string> seen{ros1_type};
  add_uses(ros1_type, &order, &seen);
  for (const std::string& used : order) {
    text += std::string(80, '=') + "\nMSG: " + used + "\n" + definitions().at(used).text;
  }
  return text;
}

}  // namespace driftlab
