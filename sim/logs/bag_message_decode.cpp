// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/bag_message_decode.h"

#include <cstring>
#include <type_traits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "sim/config/config_error.h"

namespace driftlab {

namespace {

using eprosima::fastcdr::Cdr;

// What both cursors give the decoders.
template <typename Cursor>
class Fields {
 public:
  // A sequence's length, refused when its elements (each at least
  // `element_bytes`) could not fit in what is left.
  static std::uint32_t count(Cursor& m, std::size_t element_bytes) {
    const std::uint32_t n = m.template get<std::uint32_t>();
    if (static_cast<double>(n) * static_cast<double>(element_bytes) > static_cast<double>(m.remaining())) {
      throw ConfigError({}, "a sequence of " + std::to_string(n) + " elements is longer than the message");
    }
    return n;
  }
  static Eigen::Vector3d vector3(Cursor& m) {
    const double x = m.template get<double>(), y = m.template get<double>(), z = m.template get<double>();
    return {x, y, z};
  }
  static BagPose pose(Cursor& m) {
    BagPose p;
    p.position = vector3(m);
    const double x = m.template get<double>(), y = m.template get<double>(), z = m.template get<double>(), w = m.template get<double>();
    p.orientation = Eigen::Quaterniond(w, x, y, z);
    return p;
  }
};

// CDR through Fast CDR: its encapsulation header, then aligned fields.
class CdrCursor {
 public:
  static constexpr std::size_t kHeaderMinBytes = 8 + 4;  // stamp, frame_id's length
  CdrCursor(const void* data, std::size_t size)
      : size_(size), buffer_(static_cast<char*>(const_cast<void*>(data)), size), cdr_(buffer_, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR) {
    cdr_.read_encapsulation();
  }
  template <typename T>
  T get() {
    T value;
    cdr_ >> value;
    return value;
  }
  std::string text() { return get<std::string>(); }
  std::int64_t stamp_ns() {  // builtin_interfaces/Time
    const std::int32_t sec = get<std::int32_t>();
    const std::uint32_t nanosec = get<std::uint32_t>();
    return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec;
  }
  std::int64_t header_stamp_ns() { return stamp_ns(); }  // std_msgs/Header: stamp, frame_id
  std::size_t remaining() const { return size_ - cdr_.getSerializedDataLength(); }

 private:
  std::size_t size_;
  eprosima::fastcdr::FastBuffer buffer_;
  Cdr cdr_;
};

// ROS 1's serialization, bounds checked at every read.
class Ros1Cursor {
 public:
  static constexpr std::size_t kHeaderMinBytes = 4 + 8 + 4;  // seq, stamp, frame_id's length
  Ros1Cursor(const void* data, std::size_t size) : data_(static_cast<const std::uint8_t*>(data)), size_(size) {}
  template <typename T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));  // little-endian, as every machine driftlab builds on
    return value;
  }
  std::string text() {
    const std::uint32_t n = get<std::uint32_t>();
    const std::uint8_t* bytes = take(n);
    return std::string(reinterpret_cast<const char*>(bytes), n);
  }
  std::int64_t stamp_ns() {  // ros::Time: unsigned seconds, then nanoseconds
    const std::uint32_t sec = get<std::uint32_t>();
    const std::uint32_t nsec = get<std::uint32_t>();
    return static_cast<std::int64_t>(sec) * 1'000'000'000 + nsec;
  }
  std::int64_t header_stamp_ns() {  // std_msgs/Header: seq, stamp, frame_id
    get<std::uint32_t>();
    return stamp_ns();
  }
  std::size_t remaining() const { return size_ - at_; }

 private:
  const std::uint8_t* take(std::size_t n) {
    if (n > size_ - at_) {
      throw ConfigError({}, "the message ends early: " + std::to_string(n) + " bytes wanted at byte " + std::to_string(at_) + " of " +
                                std::to_string(size_));
    }
    const std::uint8_t* p = data_ + at_;
    at_ += n;
    return p;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

constexpr std::size_t kStringMinBytes = 4;  // its length

// The types without a header (their stamp the receive time, or each
// transform's own): false for any other type.
template <typename Cursor>
bool decode_headerless(const std::string& type, BagStamp stamp, Cursor& m, std::vector<BagMessage>* out) {
  using F = Fields<Cursor>;
  if (type == "tf2_msgs/TFMessage") {
    const std::uint32_t n = F::count(m, Cursor::kHeaderMinBytes + kStringMinBytes + 7 * 8);
    for (std::uint32_t i = 0; i < n; ++i) {
      TransformMessage t;
      t.stamp = stamp;
      t.stamp.header_ns = m.header_stamp_ns();
      t.parent_frame = m.text();
      t.child_frame = m.text();
      t.transform = F::pose(m);
      out->push_back(std::move(t));
    }
    return true;
  }
  if (type == "std_msgs/UInt8") {
    stamp.header_ns = stamp.receive_ns;
    out->push_back(UInt8Message{stamp, m.template get<std::uint8_t>()});
    return true;
  }
  if (type == "std_msgs/UInt8MultiArray") {
    stamp.header_ns = stamp.receive_ns;
    const std::uint32_t dims = F::count(m, kStringMinBytes + 4 + 4);  // MultiArrayLayout: its dimensions, then data_offset
    for (std::uint32_t i = 0; i < dims; ++i) m.text(), m.template get<std::uint32_t>(), m.template get<std::uint32_t>();
    m.template get<std::uint32_t>();
    UInt8ArrayMessage a{stamp, {}};
    const std::uint32_t n = F::count(m, 1);
    a.values.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) a.values.push_back(m.template get<std::uint8_t>());
    out->push_back(std::move(a));
    return true;
  }
  return false;
}

// Long: one branch a message type, each the type's fields in order.
template <typename Cursor>
void decode(const std::string& type, std::int64_t receive_ns, Cursor& m, std::vector<BagMessage>* out) {
  using F = Fields<Cursor>;
  BagStamp stamp;
  stamp.receive_ns = receive_ns;
  if (decode_headerless(type, stamp, m, out)) return;
  stamp.header_ns = m.header_stamp_ns();
  std::string frame_id = m.text();
  if (type == "nav_msgs/Odometry") {
    OdometryMessage o;
    o.stamp = stamp;
    o.frame_id = std::move(frame_id);
    o.child_frame_id = m.text();
    o.pose = F::pose(m);
    for (double& c : o.pose_covariance) c = m.template get<double>();
    o.linear_m_s = F::vector3(m);
    o.angular_rad_s = F::vector3(m);
    out->push_back(std::move(o));
  } else if (type == "sensor_msgs/Range") {
    RangeMessage r;
    r.stamp = stamp;
    r.frame_id = std::move(frame_id);
    m.template get<std::uint8_t>();  // radiation_type
    m.template get<float>();         // field_of_view
    r.min_range_m = m.template get<float>();
    r.max_range_m = m.template get<float>();
    r.range_m = m.template get<float>();
    out->push_back(std::move(r));
  } else if (type == "geometry_msgs/PoseStamped") {
    out->push_back(PoseStampedMessage{stamp, std::move(frame_id), F::pose(m)});
  } else if (type == "geometry_msgs/PoseWithCovarianceStamped") {
    PoseWithCovarianceStampedMessage p{stamp, std::move(frame_id), F::pose(m)};
    for (double& c : p.covariance) c = m.template get<double>();
    out->push_back(std::move(p));
  } else if (type == "sensor_msgs/LaserScan") {
    LaserScanMessage l;
    l.stamp = stamp;
    l.frame_id = std::move(frame_id);
    l.angle_min_rad = m.template get<float>();
    m.template get<float>();  // angle_max
    l.angle_increment_rad = m.template get<float>();
    m.template get<float>(), m.template get<float>();  // time_increment, scan_time
    l.range_min_m = m.template get<float>();
    l.range_max_m = m.template get<float>();
    const std::uint32_t n = F::count(m, 4);
    l.ranges_m.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) l.ranges_m.push_back(m.template get<float>());
    out->push_back(std::move(l));  // intensities left unread
  } else if (type == "sensor_msgs/JointState") {
    JointStateMessage j;
    j.stamp = stamp;
    const std::uint32_t names = F::count(m, kStringMinBytes);
    j.names.reserve(names);
    for (std::uint32_t i = 0; i < names; ++i) j.names.push_back(m.text());
    const std::uint32_t positions = F::count(m, 8);
    j.positions.reserve(positions);
    for (std::uint32_t i = 0; i < positions; ++i) j.positions.push_back(m.template get<double>());
    out->push_back(std::move(j));  // velocity and effort left unread
  }
}

}  // namespace

void decode_bag_message(MessageEncoding encoding, const std::string& type, std::int64_t receive_ns, const void* data,
                        std::size_t size, std::vector<BagMessage>* out) {
  if (encoding == MessageEncoding::kCdr) {
    CdrCursor m(data, size);
    decode(type, receive_ns, m, out);
  } else {
    Ros1Cursor m(data, size);
    decode(type, receive_ns, m, out);
  }
}

std::string ros1_type_name(const std::string& type) {
  const std::size_t at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

}  // namespace driftlab
