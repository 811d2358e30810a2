// SPDX-License-Identifier: Apache-2.0
// Dead reckoning (§1.3.3): integrates wheel-encoder increments into a pose with
// the nominal geometry, by Eq 1.1:
//   Δθ = (Δr − Δl) / d,   Δs = (Δr + Δl) / 2.
#pragma once

#include <optional>
#include <string>

#include "estimators/diff_drive_geometry.h"
#include "estimators/encoder_reading.h"
#include "estimators/pose2.h"
#include "estimators/odometry_driven_estimator.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {

// How one increment (Δs, Δθ) moves the pose.
enum class OdometryIntegration {
  // The notes' model (§1.3.3): travel Δs straight at the old heading θ, then
  // turn Δθ. Exact for straight runs and pure turns; on arcs its error per
  // step is O(Δs·Δθ).
  kStraightThenTurn,
  // Travel along the circular arc of length Δs that turns Δθ: exact for any
  // increment with constant wheel speeds.
  kArc,
};

// Moves X_map_base by one increment along the robot's x axis.
Pose2 integrate_increment(const Pose2& X_map_base, double delta_s_m, double delta_theta_rad,
                          OdometryIntegration integration);

class DeadReckoning final : public OdometryDrivenEstimator {
 public:
  DeadReckoning(std::string name, DiffDriveGeometry geometry, Pose2 X_map_base_start,
                OdometryIntegration integration = OdometryIntegration::kStraightThenTurn,
                OdometryCorrection correction = {});

  Pose2 pose_map_base() const override { return X_map_base_; }

  // Distance travelled (Σ|Δs|) and amount turned (Σ|Δθ|) so far, by the encoders.
  double travelled_m() const { return travelled_m_; }
  double turned_rad() const { return turned_rad_; }

 private:
  void on_increment(const OdometryIncrement& step) override;

  OdometryIntegration integration_;
  Pose2 X_map_base_;
  double travelled_m_ = 0.0;
  double turned_rad_ = 0.0;
};

}  // namespace driftlab
