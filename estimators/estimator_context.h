// SPDX-License-Identifier: Apache-2.0
// Everything an estimator gets from driftlab besides its readings and its own
// settings: the robot, the map, the start and a seeded random stream. The
// built-in types and a plugin's are made from the same context
// (estimator_plugin.h), so a user's estimator can know all a built-in one knows.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "estimators/diff_drive_geometry.h"
#include "estimators/laser_scan.h"
#include "estimators/map2d.h"
#include "estimators/pose2.h"
#include "estimators/random_stream.h"

namespace driftlab {

// The robot's sonar ring as an estimator may know it.
struct SonarRing2D {
  std::vector<Pose2> X_base_sonar;  // one pose a transducer, by index (SonarReading::transducer)
  double max_range_m = 0.0;         // a reading with no echo reads this, max_range set
  double min_range_m = 0.0;         // the blanking: nothing nearer is ever read
  double cone_half_angle_rad = 0.0;
  bool fires = false;               // false: no sonar readings will come
};

struct EstimatorContext {
  std::string name;              // the key under `estimators:`
  DiffDriveGeometry geometry;    // the nominal geometry, with odometry_calibration applied
  SonarRing2D sonars;
  LaserGeometry laser;           // present: laser scans will come
  std::shared_ptr<const Map2D> map;  // null when the config names no world
  Pose2 X_map_base_start;        // the true start pose (a localization filter may ignore it)
  // start.sigma as a covariance of (x, y, θ) in the map frame: how well the
  // start is known. Zero: known exactly.
  Eigen::Matrix3d start_covariance = Eigen::Matrix3d::Zero();
  std::uint64_t seed = 0;        // the run's seed
  // A stream of its own, named "estimator/<name>[/<suffix>]" under the run's
  // seed: same seed, same draws; another estimator's draws never shift it.
  RandomStream random_stream(std::string_view suffix = {}) const {
    std::string stream = "estimator/" + name;
    if (!suffix.empty()) stream += "/" + std::string(suffix);
    return RandomStream(seed, stream);
  }
};

}  // namespace driftlab
