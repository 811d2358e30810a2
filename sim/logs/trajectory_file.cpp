// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/trajectory_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "sim/config/clock_ns.h"
#include "sim/config/config_error.h"
#include "sim/config/json_text.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/bag_log.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/log_text.h"

namespace driftlab {

namespace {

namespace fs = std::filesystem;

// The yaw of a unit quaternion's rotation, as the bag readers take it
// (bag_log.h's yaw_of), and whether its roll or pitch passes the bound.
double planar_yaw(double qx, double qy, double qz, double qw, bool* tilted) {
  const double roll = std::atan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy));
  const double pitch = std::asin(std::clamp(2.0 * (qw * qy - qz * qx), -1.0, 1.0));
  *tilted = std::abs(roll) > kMostTilt_rad || std::abs(pitch) > kMostTilt_rad;
  return yaw_of(Eigen::Quaterniond(qw, qx, qy, qz));
}

// The quaternion's fields normalized, or a ConfigError at its line.
void unit_quaternion(const std::string& path, int line, double* qx, double* qy, double* qz, double* qw) {
  const double norm = std::sqrt(*qx * *qx + *qy * *qy + *qz * *qz + *qw * *qw);
  if (!(norm > 0.5 && norm < 1.5)) throw ConfigError({path, line, 0}, "qx qy qz qw must be a unit quaternion");
  *qx /= norm, *qy /= norm, *qz /= norm, *qw /= norm;
}

void add_pose(TrajectoryFile* file, int line, double t_s, double x, double y, double yaw, bool tilted) {
  check_planar_pose(x, y, yaw, {file->path, line, 0});
  if (!file->poses.empty() && !(t_s > file->poses.back().t_s)) {
    throw ConfigError({file->path, line, 0}, "stamp " + shortest_text(t_s) + (t_s == file->poses.back().t_s ? " repeats" : " goes back from") +
                                                 " the one before (" + shortest_text(file->poses.back().t_s) + " s): stamps must increase");
  }
  file->poses.push_back({t_s, {x, y, wrap_angle(yaw)}});
  file->lines.push_back(line);
  file->tilted += tilted;
}

void read_tum(TrajectoryFile* file) {
  for (const LogRecord& r : read_log_records(file->path, {"t_s", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"})) {
    double qx = r.values[4], qy = r.values[5], qz = r.values[6], qw = r.values[7];
    unit_quaternion(file->path, r.line, &qx, &qy, &qz, &qw);
    bool tilted = false;
    const double yaw = planar_yaw(qx, qy, qz, qw, &tilted);
    add_pose(file, r.line, r.values[0], r.values[1], r.values[2], yaw, tilted);
  }
}

void read_kitti(TrajectoryFile* file) {
  file->stamped = false;
  std::vector<std::string> columns = {"r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"};
  int index = 0;
  for (const LogRecord& r : read_log_records(file->path, columns)) {
    const std::vector<double>& v = r.values;
    // The yaw of R, and its tilt: the angle of its z axis from the vertical.
    const double yaw = std::atan2(v[4], v[0]);
    const bool tilted = std::acos(std::clamp(v[10], -1.0, 1.0)) > kMostTilt_rad;
    add_pose(file, r.line, static_cast<double>(index++), v[3], v[7], yaw, tilted);
  }
}

// The header's names, lower case, of a CSV file's first line that holds any.
std::vector<std::string> csv_header(const std::string& path) {
  std::vector<std::string> names;
  bool found = false;
  for_each_content_line(path, [&](int, const std::string& content) {
    if (found) return;
    found = true;
    std::string name;
    for (const char c : content + ",") {
      if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
        if (!name.empty()) names.push_back(name), name.clear();
      } else {
        name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      }
    }
  });
  return names;
}

void read_csv(TrajectoryFile* file) {
  const std::vector<std::string> names = csv_header(file->path);
  const auto column = [&](std::initializer_list<const char*> aliases) -> int {
    for (const char* alias : aliases) {
      const auto at = std::find(names.begin(), names.end(), alias);
      if (at != names.end()) return static_cast<int>(at - names.begin());
    }
    return -1;
  };
  const int t = column({"t", "t_s", "time", "timestamp", "stamp"}), x = column({"x", "x_m"}), y = column({"y", "y_m"});
  const int yaw = column({"yaw", "theta", "theta_rad", "yaw_rad"});
  const int qx = column({"qx"}), qy = column({"qy"}), qz = column({"qz"}), qw = column({"qw"});
  const bool quaternion = qx >= 0 && qy >= 0 && qz >= 0 && qw >= 0;
  if (t != 0 || x < 0 || y < 0 || (yaw < 0 && !quaternion)) {
    throw ConfigError({file->path, 1, 0}, "a CSV trajectory needs a header naming t (first), x, y and yaw, or x, y, qx, qy, qz, qw; got '" +
                                              [&] {
                                                std::string joined;
                                                for (const std::string& n : names) joined += (joined.empty() ? "" : ",") + n;
                                                return joined;
                                              }() + "'");
  }
  std::vector<std::string> columns(names.begin(), names.end());
  columns[0] = "t_s";
  for (const LogRecord& r : read_log_records(file->path, columns)) {
    const std::vector<double>& v = r.values;
    bool tilted = false;
    double heading = 0.0;
    if (yaw >= 0) {
      heading = v[static_cast<std::size_t>(yaw)];
    } else {
      double a = v[static_cast<std::size_t>(qx)], b = v[static_cast<std::size_t>(qy)], c = v[static_cast<std::size_t>(qz)],
             d = v[static_cast<std::size_t>(qw)];
      unit_quaternion(file->path, r.line, &a, &b, &c, &d);
      heading = planar_yaw(a, b, c, d, &tilted);
    }
    add_pose(file, r.line, v[0], v[static_cast<std::size_t>(x)], v[static_cast<std::size_t>(y)], heading, tilted);
  }
}

// A driftlab `.cov` beside a TUM file: at the same stamps, in the same order.
void read_covariances(TrajectoryFile* file, const std::string& path) {
  const std::vector<LogRecord> records =
      read_log_records(path, {"t_s", "cov_xx_m2", "cov_xy_m2", "cov_xtheta_m_rad", "cov_yy_m2", "cov_ytheta_m_rad", "cov_thetatheta_rad2"});
  if (records.size() != file->poses.size()) {
    throw ConfigError({path, 0, 0}, "holds " + std::to_string(records.size()) + " covariances for the " +
                                        std::to_string(file->poses.size()) + " poses of " + file->path + ": one a pose, at its stamp");
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::vector<double>& v = records[i].values;
    if (v[0] != file->poses[i].t_s) {
      throw ConfigError({path, records[i].line, 0}, "stamp " + shortest_text(v[0]) + " is not the pose's (" +
                                                        shortest_text(file->poses[i].t_s) + " s, " + file->path + ")");
    }
    Eigen::Matrix3d c;
    c << v[1], v[2], v[3], v[2], v[4], v[5], v[3], v[5], v[6];
    file->covariances.push_back(c);
  }
  file->covariance_path = path;
}

TrajectoryFileFormat format_of(const std::string& path) {
  const std::string ending = fs::path(path).extension().string();
  if (ending == ".kitti") return TrajectoryFileFormat::kKitti;
  if (ending == ".csv") return TrajectoryFileFormat::kCsv;
  if (ending == ".tum") return TrajectoryFileFormat::kTum;
  // A .txt (or anything else): by the first record's field count.
  std::size_t fields = 0;
  bool found = false;
  for_each_content_line(path, [&](int, const std::string& content) {
    if (found) return;
    found = true;
    std::istringstream words(content);
    std::string word;
    while (words >> word) ++fields;
  });
  if (fields == 12) return TrajectoryFileFormat::kKitti;
  if (fields == 8) return TrajectoryFileFormat::kTum;
  throw ConfigError({path, 1, 0}, "is not a TUM (8 fields a line) or KITTI (12) trajectory, nor a .csv: give --format");
}

}  // namespace

TrajectoryFile read_trajectory_file(const std::string& path, TrajectoryFileFormat format) {
  check_input_file(path);
  TrajectoryFile file;
  file.path = path;
  file.name = fs::path(path).stem().string();
  if (format == TrajectoryFileFormat::kAuto) format = format_of(path);
  switch (format) {
    case TrajectoryFileFormat::kTum: read_tum(&file); break;
    case TrajectoryFileFormat::kKitti: read_kitti(&file); break;
    case TrajectoryFileFormat::kCsv: read_csv(&file); break;
    case TrajectoryFileFormat::kAuto: break;
  }
  if (file.poses.size() < 2) {
    throw ConfigError({path, 0, 0}, "holds " + std::to_string(file.poses.size()) + (file.poses.size() == 1 ? " pose" : " poses") +
                                        ": a trajectory needs two at least");
  }
  if (format == TrajectoryFileFormat::kTum) {
    const fs::path cov = fs::path(path).replace_extension(".cov");
    std::error_code error;
    if (fs::is_regular_file(cov, error)) read_covariances(&file, cov.string());
  }
  return file;
}

namespace {

// The (x, y, yaw) block of a ROS pose covariance, or none when it is marked unknown.
bool planar_covariance(const RosPoseCovariance& c, Eigen::Matrix3d* out) {
  if (c[0] == -1.0) return false;
  const int index[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) (*out)(i, j) = c[static_cast<std::size_t>(6 * index[i] + index[j])];
  }
  return true;
}

std::string topic_list(const BagReader& bag) {
  std::string list;
  for (const BagTopic& t : bag.topics()) list += (list.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  return list.empty() ? "none" : list;
}

}  // namespace

bool is_bag_path(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return fs::is_regular_file(fs::path(path) / "metadata.yaml", error);
  const std::string ending = fs::path(path).extension().string();
  return ending == ".bag" || ending == ".db3" || ending == ".mcap";
}

TrajectoryFile read_bag_trajectory(const std::string& bag_path, const std::string& topic, const std::string& tf_parent,
                                   const std::string& tf_child) {
  const std::unique_ptr<BagReader> bag = open_bag(bag_path);
  TrajectoryFile file;
  file.path = bag_path;
  file.name = topic.empty() ? tf_child : topic.substr(topic.find_last_of('/') + 1);
  const SourcePosition where{bag_path, 0, 0};
  const BagTopic* found = topic.empty() ? nullptr : bag->find(topic);
  if (!topic.empty() && !found) throw ConfigError(where, "has no topic " + topic + "; its topics: " + topic_list(*bag));
  const std::string type = found ? found->type : "";
  if (found && type != "nav_msgs/Odometry" && type != "geometry_msgs/PoseWithCovarianceStamped" && type != "geometry_msgs/PoseStamped") {
    throw ConfigError(where, "topic " + topic + " is " + type + "; a trajectory comes from nav_msgs/Odometry, "
                             "geometry_msgs/PoseWithCovarianceStamped, geometry_msgs/PoseStamped or a tf frame pair; its topics: " +
                             topic_list(*bag));
  }
  if (type == "nav_msgs/Odometry" || type == "geometry_msgs/PoseWithCovarianceStamped") {
    int index = 0;
    bool any_unknown = false;
    std::vector<Eigen::Matrix3d> covariances;
    for (const BagMessage& message : bag->read(topic)) {
      ++index;
      const auto* odometry = std::get_if<OdometryMessage>(&message);
      const auto* with = std::get_if<PoseWithCovarianceStampedMessage>(&message);
      const BagStamp& stamp = odometry ? odometry->stamp : with->stamp;
      const BagPose& pose = odometry ? odometry->pose : with->pose;
      double qx = pose.orientation.x(), qy = pose.orientation.y(), qz = pose.orientation.z(), qw = pose.orientation.w();
      unit_quaternion(bag_path + ", topic " + topic + ", message " + std::to_string(index), 0, &qx, &qy, &qz, &qw);
      bool tilted = false;
      const double yaw = planar_yaw(qx, qy, qz, qw, &tilted);
      add_pose(&file, index, seconds_from_ns(stamp.header_ns), pose.position.x(), pose.position.y(), yaw, tilted);
      Eigen::Matrix3d c;
      if (planar_covariance(odometry ? odometry->pose_covariance : with->covariance, &c)) {
        covariances.push_back(c);
      } else {
        any_unknown = true;
      }
    }
    if (!any_unknown) file.covariances = std::move(covariances), file.covariance_path = bag_path + ", topic " + topic;
  } else {
    BagTruthSource source;
    source.topic = topic;
    source.tf_parent = tf_parent, source.tf_child = tf_child;
    source.where = where;
    for (const LogRecord& r : bag_truth_records(*bag, source)) add_pose(&file, r.line, r.values[0], r.values[1], r.values[2], r.values[3], false);
  }
  if (file.poses.size() < 2) {
    throw ConfigError(where, (topic.empty() ? "tf " + tf_parent + " -> " + tf_child : "topic " + topic) + " holds " +
                                 std::to_string(file.poses.size()) + " poses: a trajectory needs two at least");
  }
  return file;
}

RunFolderTrajectories read_run_folder_trajectories(const std::string& folder) {
  const fs::path dir(folder);
  RunFolderTrajectories out;
  out.truth = read_trajectory_file((dir / "truth.tum").string(), TrajectoryFileFormat::kTum);
  out.truth.name = "truth";
  const JsonValue metrics = read_json_file((dir / "metrics.json").string());
  if (!metrics.contains("estimators") || !metrics["estimators"].is_object()) {
    throw ConfigError({(dir / "metrics.json").string(), 0, 0}, "names no estimators: not a run folder driftlab wrote");
  }
  for (const auto& [name, value] : metrics["estimators"].items()) {
    (void)value;
    out.estimates.push_back(read_trajectory_file((dir / (name + ".tum")).string(), TrajectoryFileFormat::kTum));
  }
  return out;
}

}  // namespace driftlab
