// SPDX-License-Identifier: Apache-2.0
// A trajectory written by an estimator that ran outside driftlab (or by a
// run), read from its file and projected to the plane, for `driftlab score`:
//   TUM     "t x y z qx qy qz qw" a line; its covariance, when a driftlab
//           `.cov` lies beside it (same stem), "t xx xy xθ yy yθ θθ" a line
//           at the same stamps;
//   KITTI   "r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz" a line, no stamps
//           (matched pose by pose, as evo does);
//   CSV     a header naming the columns: t, x, y and yaw, or t, x, y, qx, qy,
//           qz, qw (z and any other column ignored).
// The plane's pose is x, y and the yaw of the rotation (its Z-Y-X Euler
// yaw); a pose tilted more than kMostTilt_rad in roll or pitch is counted,
// for a warning. Stamps must increase; every field is a finite number; a bad
// one is a ConfigError at its file and line.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimators/trajectory.h"

namespace driftlab {

enum class TrajectoryFileFormat { kAuto, kTum, kKitti, kCsv };

inline constexpr double kMostTilt_rad = 0.1;  // about 6°: more is no longer a planar robot

struct TrajectoryFile {
  std::string name;  // what it is scored as: the file's stem, or a run folder's estimator
  std::string path;
  bool stamped = true;  // false: KITTI, its stamps the poses' indices
  Trajectory poses;
  std::vector<int> lines;                     // each pose's line, for messages
  std::vector<Eigen::Matrix3d> covariances;   // one a pose, or none
  std::string covariance_path;                // where they came from
  std::size_t tilted = 0;                     // poses whose roll or pitch exceeds kMostTilt_rad
};

// kAuto: by the file's ending (.tum, .txt with eight columns: TUM; .kitti or
// twelve columns: KITTI; .csv: CSV).
TrajectoryFile read_trajectory_file(const std::string& path, TrajectoryFileFormat format = TrajectoryFileFormat::kAuto);

// A topic of a ROS 1 or ROS 2 bag (nav_msgs/Odometry,
// geometry_msgs/PoseWithCovarianceStamped or PoseStamped: the first two with
// their covariance's x, y, yaw entries, unless it is marked unknown), or
// with `topic` empty the transform from `tf_parent` to `tf_child` on /tf and
// /tf_static, at the messages' header stamps. A topic of another type is a
// ConfigError that lists the bag's topics and their types.
TrajectoryFile read_bag_trajectory(const std::string& bag_path, const std::string& topic, const std::string& tf_parent = "",
                                   const std::string& tf_child = "");
// Whether `path` is a bag (a .bag, .db3 or .mcap file, or a folder with metadata.yaml).
bool is_bag_path(const std::string& path);

// A driftlab run folder: its truth (truth.tum) and each estimate it wrote
// (<name>.tum, with <name>.cov when there is one), in the folder's order of
// metrics.json's estimators.
struct RunFolderTrajectories {
  TrajectoryFile truth;
  std::vector<TrajectoryFile> estimates;
};
RunFolderTrajectories read_run_folder_trajectories(const std::string& folder);

}  // namespace driftlab
