// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/run_bag_messages.h"

#include <cmath>
#include <limits>

#include "estimators/occupancy_grid.h"
#include "estimators/wheel_odometry.h"
#include "sim/config/clock_ns.h"
#include "sim/logs/bag_log.h"
#include "sim/model/world_map.h"

namespace driftlab {

namespace {

ros::Time stamp_of(double t_s) {
  const std::int64_t ns = ns_from_seconds(t_s);
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(ns, 0)));
  return stamp;
}
// A bag holds no message before 1 ns.
ros::Time bag_time(double t_s) { return std::max(stamp_of(t_s), ros::TIME_MIN); }

geometry_msgs::Quaternion quaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

geometry_msgs::Pose pose_of(const Pose2& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x_m;
  m.position.y = p.y_m;
  m.orientation = quaternion(quaternion_of_yaw(p.theta_rad));
  return m;
}

geometry_msgs::TransformStamped transform(double t_s, const std::string& parent, const std::string& child, const Pose2& p) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp_of(t_s);
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = p.x_m;
  m.transform.translation.y = p.y_m;
  m.transform.rotation = quaternion(quaternion_of_yaw(p.theta_rad));
  return m;
}

// The smallest float32 at or above x: a Range's max_range that no reading below the model's maximum reaches.
float float_at_or_above(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The map as nav_msgs/OccupancyGrid (0 free, 100 occupied, -1 unknown),
// its cells kGridCell_m square, coarser for a map that would need over
// kMostGridCells of them.
constexpr double kGridCell_m = 0.05;
constexpr double kMostGridCells = 4e6;
bool occupancy_grid(const EstimationSetup& setup, double t0, nav_msgs::OccupancyGrid* out) {
  const Map2D map = build_map(setup.world);
  Eigen::Vector2d lo, hi;
  if (!map.bounds(&lo, &hi)) return false;  // nothing to rasterize
  double cell_m = kGridCell_m;
  const double area_m2 = (hi.x() - lo.x() + 4 * cell_m) * (hi.y() - lo.y() + 4 * cell_m);
  if (area_m2 / (cell_m * cell_m) > kMostGridCells) cell_m = std::sqrt(area_m2 / kMostGridCells);
  const OccupancyGrid grid = OccupancyGrid::from_map(map, cell_m);
  nav_msgs::OccupancyGrid& m = *out;
  m.header.stamp = stamp_of(t0);
  m.header.frame_id = "map";
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(grid.resolution_m());
  m.info.width = static_cast<std::uint32_t>(grid.columns());
  m.info.height = static_cast<std::uint32_t>(grid.rows());
  m.info.origin = pose_of(grid.origin());
  m.data.reserve(grid.cells().size());
  for (const CellState c : grid.cells()) m.data.push_back(c == CellState::kFree ? 0 : c == CellState::kOccupied ? 100 : -1);
  return true;
}

// What holds for the whole run, at its start: the config, the sensors' mounts, the map.
void write_static_messages(const EstimationSetup& setup, double t0, RunBagSink* sink) {
  std_msgs::String scenario;
  scenario.data = setup.source_text;
  sink->write("/driftlab/scenario", bag_time(t0), scenario);

  // The sensors' mounts: each sonar, and the laser when it runs.
  tf2_msgs::TFMessage mounts;
  const auto mount = [&](const std::string& link, const Eigen::Isometry3d& X_base_link) {
    geometry_msgs::TransformStamped m;
    m.header.stamp = stamp_of(t0);
    m.header.frame_id = "base_link";
    m.child_frame_id = link;
    const Eigen::Vector3d p = X_base_link.translation();
    m.transform.translation.x = p.x();
    m.transform.translation.y = p.y();
    m.transform.translation.z = p.z();
    m.transform.rotation = quaternion(Eigen::Quaterniond(X_base_link.linear()));
    mounts.transforms.push_back(m);
  };
  for (const SonarMount& sonar : setup.robot.sonars) mount(sonar.link_name, sonar.X_base_sonar);
  if (setup.robot.laser && setup.laser.enabled) mount(setup.robot.laser->link_name, setup.robot.laser->X_base_laser);
  if (!mounts.transforms.empty()) sink->write("/tf_static", bag_time(t0), mounts);

  visualization_msgs::MarkerArray map;
  visualization_msgs::Marker outline;
  outline.header.stamp = stamp_of(t0);
  outline.header.frame_id = "map";
  outline.ns = "driftlab_map";
  outline.type = visualization_msgs::Marker::LINE_LIST;
  outline.action = visualization_msgs::Marker::ADD;
  outline.pose.orientation.w = 1.0;
  outline.scale.x = 0.03;
  outline.color.r = outline.color.g = outline.color.b = 0.2f;
  outline.color.a = 1.0f;
  for (const Segment2& segment : build_map(setup.world).segments()) {
    for (const Eigen::Vector2d& end : {segment.from_m, segment.to_m}) {
      geometry_msgs::Point point;
      point.x = end.x();
      point.y = end.y();
      outline.points.push_back(point);
    }
  }
  if (!outline.points.empty()) {
    map.markers.push_back(outline);
    sink->write("/map_outline", bag_time(t0), map);
  }
  if (nav_msgs::OccupancyGrid grid; occupancy_grid(setup, t0, &grid)) sink->write("/map", bag_time(t0), grid);
}

// At every encoder sample: the wheel angles, and the truth.
void write_encoder_samples(const EstimationSetup& setup, const RunResult& result, RunBagSink* sink) {
  const DiffDriveGeometry geometry = setup.robot.nominal_geometry();
  const double rad_per_tick = 2.0 * M_PI / geometry.ticks_per_wheel_rev;
  for (std::size_t i = 0; i < result.encoder_readings.size(); ++i) {
    const EncoderReading& r = result.encoder_readings[i];
    sensor_msgs::JointState joints;
    joints.header.stamp = stamp_of(r.t_s);
    joints.name = {setup.robot.left_wheel.joint_name, setup.robot.right_wheel.joint_name};
    joints.position = {static_cast<double>(r.left_ticks) * rad_per_tick, static_cast<double>(r.right_ticks) * rad_per_tick};
    sink->write("/joint_states", bag_time(r.t_s), joints);
    if (i < result.encoder_truth.size()) {
      const TimedPose& truth = result.encoder_truth[i];
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(transform(truth.t_s, "map", "base_link", truth.pose));
      sink->write("/tf", bag_time(truth.t_s), tf);
      geometry_msgs::PoseStamped pose;
      pose.header.stamp = stamp_of(truth.t_s);
      pose.header.frame_id = "map";
      pose.pose = pose_of(truth.pose);
      sink->write("/truth", bag_time(truth.t_s), pose);
    }
  }
}

// At every record: the clock, and each estimate with its frames.
void write_records(const EstimationSetup& setup, const RunResult& result, RunBagSink* sink) {
  const DiffDriveGeometry odometry_geometry = setup.odometry_geometry();
  Pose2 X_odom_base;  // the raw wheel odometry up to the record
  std::size_t next_reading = 0;
  const std::size_t records = result.estimates.empty() ? result.truth.size() : result.estimates.front().trajectory.size();
  for (std::size_t k = 0; k < records; ++k) {
    const double t = result.estimates.empty() ? result.truth[k].t_s : result.estimates.front().trajectory[k].t_s;
    while (next_reading < result.encoder_readings.size() && result.encoder_readings[next_reading].t_s <= t) {
      if (next_reading > 0) {
        X_odom_base = apply_increment(X_odom_base, wheel_increment(odometry_geometry, result.encoder_readings[next_reading - 1],
                                                                   result.encoder_readings[next_reading]));
      }
      ++next_reading;
    }
    rosgraph_msgs::Clock clock;
    clock.clock = stamp_of(t);
    sink->write("/clock", bag_time(t), clock);
    tf2_msgs::TFMessage tf;
    for (const EstimateResult& estimate : result.estimates) {
      const Pose2& X_map_base = estimate.trajectory[k].pose;
      tf.transforms.push_back(transform(t, "map", estimate.name + "/odom", X_map_base.compose(X_odom_base.inverse())));
      tf.transforms.push_back(transform(t, estimate.name + "/odom", estimate.name + "/base_link", X_odom_base));
      nav_msgs::Odometry odometry;
      odometry.header.stamp = stamp_of(t);
      odometry.header.frame_id = "map";
      odometry.child_frame_id = estimate.name + "/base_link";
      odometry.pose.pose = pose_of(X_map_base);
      if (k < estimate.covariances.size()) {
        const Eigen::Matrix3d& c = estimate.covariances[k];
        const int index[3] = {0, 1, 5};  // x, y, yaw of ROS's (x, y, z, roll, pitch, yaw)
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) odometry.pose.covariance[6 * index[i] + index[j]] = c(i, j);
        }
      } else {
        odometry.pose.covariance[0] = -1.0;  // REP 105 / nav_msgs: unknown covariance
      }
      sink->write("/estimate/" + estimate.name, bag_time(t), odometry);
    }
    if (!tf.transforms.empty()) sink->write("/tf", bag_time(t), tf);
  }
}

// Every sonar reading and laser scan, each with its kinds.
void write_sensor_readings(const EstimationSetup& setup, const RunResult& result, RunBagSink* sink) {
  // Sonar readings and their kinds.
  const float max_range = float_at_or_above(setup.sonar.model.max_range_m);
  for (const SonarRecord& record : result.sonar) {
    sensor_msgs::Range range;
    range.header.stamp = stamp_of(record.reading.t_s);
    range.header.frame_id = setup.robot.sonars.at(static_cast<std::size_t>(record.reading.transducer)).link_name;
    range.radiation_type = sensor_msgs::Range::ULTRASOUND;
    range.field_of_view = static_cast<float>(2.0 * setup.sonar.cone_half_angle_rad);
    range.min_range = static_cast<float>(setup.sonar.model.min_range_m);
    range.max_range = max_range;
    range.range = record.reading.max_range ? std::numeric_limits<float>::infinity() : static_cast<float>(record.reading.range_m);
    sink->write("/sonar", bag_time(record.reading.t_s), range);
    std_msgs::UInt8 kind;
    kind.data = static_cast<std::uint8_t>(record.kind);
    sink->write("/driftlab/sonar_kind", bag_time(record.reading.t_s), kind);
  }
  // Laser scans as sensor_msgs/LaserScan (REP 117: +Inf where nothing
  // returned), each beam's kind beside them.
  if (!result.laser.empty() && setup.robot.laser) {
    const LaserGeometry g = laser_geometry(setup.robot, setup.laser);
    for (const LaserScanRecord& record : result.laser) {
      sensor_msgs::LaserScan scan;
      scan.header.stamp = stamp_of(record.scan.t_s);
      scan.header.frame_id = setup.robot.laser->link_name;
      scan.angle_min = static_cast<float>(g.angle_min_rad);
      scan.angle_max = static_cast<float>(g.beam_angle_rad(g.beams - 1));
      scan.angle_increment = static_cast<float>(g.angle_increment_rad);
      scan.scan_time = static_cast<float>(g.period_s);
      scan.range_min = static_cast<float>(g.range_min_m);
      scan.range_max = static_cast<float>(g.range_max_m);
      for (const float z : record.scan.ranges_m) {
        scan.ranges.push_back(z >= static_cast<float>(g.range_max_m) ? std::numeric_limits<float>::infinity() : z);
      }
      sink->write("/scan", bag_time(record.scan.t_s), scan);
      // Each beam's kind, for the hash a replay of the bag reproduces.
      std_msgs::UInt8MultiArray kinds;
      for (const LaserReturnKind k : record.kinds) kinds.data.push_back(static_cast<std::uint8_t>(k));
      if (!kinds.data.empty()) sink->write("/driftlab/laser_kind", bag_time(record.scan.t_s), kinds);
    }
  }
}

}  // namespace

Eigen::Quaterniond quaternion_of_yaw(double yaw_rad) {
  const double z = std::sin(0.5 * yaw_rad), w = std::cos(0.5 * yaw_rad);
  for (int dz = 0; dz <= 8; ++dz) {
    for (int dw = 0; dw <= 8; ++dw) {
      // Search outwards: 0, +1, -1, +2, -2 ulps.
      double zz = z, ww = w;
      for (int i = 0; i < (dz + 1) / 2; ++i) zz = std::nextafter(zz, dz % 2 ? 2.0 : -2.0);
      for (int i = 0; i < (dw + 1) / 2; ++i) ww = std::nextafter(ww, dw % 2 ? 2.0 : -2.0);
      const Eigen::Quaterniond q(ww, 0.0, 0.0, zz);
      if (yaw_of(q) == yaw_rad) return q;
    }
  }
  return Eigen::Quaterniond(w, 0.0, 0.0, z);  // not found (a heading off ±π): the nearest
}

void write_run_messages(const EstimationSetup& setup, const RunResult& result, RunBagSink* sink) {
  const double t0 = result.encoder_readings.empty() ? 0.0 : result.encoder_readings.front().t_s;
  write_static_messages(setup, t0, sink);
  write_encoder_samples(setup, result, sink);
  write_records(setup, result, sink);
  write_sensor_readings(setup, result, sink);
}


}  // namespace driftlab
