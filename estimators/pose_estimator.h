// SPDX-License-Identifier: Apache-2.0
// The interface every pose estimator implements. Estimators see only sensor
// readings (and, later, a map and their own model parameters): never ground
// truth or simulator state. The runner and log replay drive them the same way.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimators/encoder_reading.h"
#include "estimators/laser_scan.h"
#include "estimators/pose2.h"
#include "estimators/sonar_reading.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {
class SampleSet;

// Something an estimator did that a run should report (a recovery, a reset).
struct EstimatorEvent {
  double t_s = 0.0;
  std::string what;
};
}

namespace driftlab {

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  // Name under which the estimate is recorded and scored (a scenario key).
  virtual const std::string& name() const = 0;
  // Called for every encoder sample, in time order.
  virtual void on_encoder(const EncoderReading& reading) = 0;
  // In place of encoder samples (a log of increments or velocities): one
  // motion as the robot's odometry reported it, before the estimator's own
  // systematic correction, ending at t_s; in time order.
  virtual void on_odometry(double t_s, const OdometryIncrement& raw) = 0;
  // Called for every sonar reading, in time order, when the robot's sonars run.
  virtual void on_sonar(const SonarReading& /*reading*/) {}
  // Current estimate of X_map_base.
  virtual Pose2 pose_map_base() const = 0;
  // Covariance of (x, y, θ) in the map frame, for estimators that keep one.
  virtual std::optional<Eigen::Matrix3d> covariance_map() const { return std::nullopt; }
  // The sample set of a sampled estimator (for pictures), else nullptr.
  virtual const SampleSet* sample_set() const { return nullptr; }
  // What it did during the run, in time order (at most a few hundred entries).
  virtual std::vector<EstimatorEvent> events() const { return {}; }
  // Text for the run folder's <name>.log when not empty: what a plugin wants
  // kept, or an estimator process's stderr.
  virtual std::string diagnostics() const { return {}; }
  // Called for every laser scan, in time order with the other readings,
  // when the robot's laser runs (EstimatorContext::laser says how it lies).
  virtual void on_laser_scan(const LaserScan& /*scan*/) {}
};

}  // namespace driftlab
