// SPDX-License-Identifier: Apache-2.0
// The one path from wheel odometry to a motion that every odometry-driven
// estimator shares: encoder ticks become an increment by Eq 1.1, a log's
// increments are taken as reported, and either is corrected for the
// systematic error (§1.4) before the estimator sees it.
#pragma once

#include <optional>
#include <string>

#include "estimators/diff_drive_geometry.h"
#include "estimators/encoder_reading.h"
#include "estimators/odometry_error_model.h"
#include "estimators/pose_estimator.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {

class OdometryDrivenEstimator : public PoseEstimator {
 public:
  const std::string& name() const final { return name_; }
  // The first reading only sets the tick reference; each later one is one
  // corrected increment since the reading before it.
  void on_encoder(const EncoderReading& reading) final;
  void on_odometry(double t_s, const OdometryIncrement& raw) final;

 protected:
  OdometryDrivenEstimator(std::string name, DiffDriveGeometry geometry, OdometryCorrection correction);
  // One motion of the robot, in its own frame, after the systematic correction.
  virtual void on_increment(const OdometryIncrement& corrected) = 0;

 private:
  std::string name_;
  DiffDriveGeometry geometry_;
  OdometryCorrection correction_;
  std::optional<EncoderReading> previous_;
};

}  // namespace driftlab
