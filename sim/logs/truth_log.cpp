// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/truth_log.h"

#include <algorithm>
#include <cmath>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

TruthLog read_truth_log(const std::string& path, TruthLogFormat format) {
  if (format == TruthLogFormat::kPlain) return truth_log_from_records(read_log_records(path, {"t_s", "x_m", "y_m", "theta_rad"}), {path, ""});
  std::vector<LogRecord> records = read_log_records(path, {"t_s", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"});
  for (LogRecord& r : records) {
    const std::vector<double>& v = r.values;
    const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (!(norm > 0.5 && norm < 1.5)) throw ConfigError({path, r.line, 0}, "qx qy qz qw must be a unit quaternion");
    const double qx = v[4] / norm, qy = v[5] / norm, qz = v[6] / norm, qw = v[7] / norm;
    r.values = {v[0], v[1], v[2], std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))};  // yaw
  }
  return truth_log_from_records(records, {path, ""});
}

TruthLog truth_log_from_records(const std::vector<LogRecord>& records, const LogSource& source) {
  TruthLog log;
  for (const LogRecord& r : records) {
    const std::vector<double>& v = r.values;
    if (!log.poses.empty() && v[0] <= log.poses.back().t_s) {
      ++log.dropped;
      continue;
    }
    check_planar_pose(v[1], v[2], v[3], source.at(r.line), source.prefix(r.line));
    log.poses.push_back({v[0], {v[1], v[2], wrap_angle(v[3])}});
  }
  if (log.poses.size() < 2) {
    throw ConfigError(source.at(0), source.topic.empty() ? "needs at least two poses of ground truth"
                                                         : "topic " + source.topic + " needs at least two poses of ground truth");
  }
  return log;
}

bool interpolate_truth(const Trajectory& truth, double t_s, double max_gap_s, Pose2* pose) {
  if (truth.empty() || t_s < truth.front().t_s || t_s > truth.back().t_s) return false;
  const auto after = std::lower_bound(truth.begin(), truth.end(), t_s,
                                      [](const TimedPose& sample, double t) { return sample.t_s < t; });
  if (after->t_s == t_s) {
    *pose = after->pose;  // a logged pose, bit for bit
    return true;
  }
  const TimedPose& a = *(after - 1);
  const TimedPose& b = *after;
  if (b.t_s - a.t_s > max_gap_s) return false;
  *pose = interpolate_pose(a, b, t_s);
  return true;
}

Pose2 interpolate_pose(const TimedPose& a, const TimedPose& b, double t_s) {
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.pose.x_m + u * (b.pose.x_m - a.pose.x_m), a.pose.y_m + u * (b.pose.y_m - a.pose.y_m),
          wrap_angle(a.pose.theta_rad + u * wrap_angle(b.pose.theta_rad - a.pose.theta_rad))};
}

}  // namespace driftlab
