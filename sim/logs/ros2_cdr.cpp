// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros2_cdr.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "sim/config/config_error.h"

namespace driftlab {

namespace {

using eprosima::fastcdr::Cdr;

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

// The types without a header (their stamp the receive time, or each
// transform's own): false for any other type.
bool decode_headerless(const std::string& type, BagStamp stamp, CdrMessage& m, std::vector<BagMessage>* out) {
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
    return true;
  }
  if (type == "std_msgs/UInt8") {
    stamp.header_ns = stamp.receive_ns;
    out->push_back(UInt8Message{stamp, m.get<std::uint8_t>()});
    return true;
  }
  if (type == "std_msgs/UInt8MultiArray") {
    stamp.header_ns = stamp.receive_ns;
    const std::uint32_t dims = m.count(4 + 1 + 4 + 4);  // MultiArrayLayout: its dimensions, then data_offset
    for (std::uint32_t i = 0; i < dims; ++i) m.text(), m.get<std::uint32_t>(), m.get<std::uint32_t>();
    m.get<std::uint32_t>();
    UInt8ArrayMessage a{stamp, {}};
    const std::uint32_t n = m.count(1);
    a.values.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) a.values.push_back(m.get<std::uint8_t>());
    out->push_back(std::move(a));
    return true;
  }
  return false;
}

}  // namespace

void decode_cdr_message(const std::string& type, std::int64_t receive_ns, const void* data, std::size_t size,
                        std::vector<BagMessage>* out) {
  CdrMessage m(data, size);
  BagStamp stamp;
  stamp.receive_ns = receive_ns;
  if (decode_headerless(type, stamp, m, out)) return;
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
  } else if (type == "sensor_msgs/LaserScan") {
    LaserScanMessage l;
    l.stamp = stamp;
    l.frame_id = frame_id;
    l.angle_min_rad = m.get<float>();
    m.get<float>();  // angle_max
    l.angle_increment_rad = m.get<float>();
    m.get<float>(), m.get<float>();  // time_increment, scan_time
    l.range_min_m = m.get<float>();
    l.range_max_m = m.get<float>();
    const std::uint32_t n = m.count(4);
    l.ranges_m.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) l.ranges_m.push_back(m.get<float>());
    out->push_back(std::move(l));  // intensities left unread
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


std::string ros1_type_name(const std::string& type) {
  const std::size_t at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

}  // namespace driftlab
