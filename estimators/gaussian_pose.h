// SPDX-License-Identifier: Apache-2.0
// The Gaussian pose of §4: a mean pose and a 3×3 covariance over (x, y, θ),
// in SI (m², m·rad, rad²), propagated through odometry by Eq 4.19.
#pragma once

#include <string>

#include <Eigen/Core>

#include "estimators/diff_drive_geometry.h"
#include "estimators/odometry_error_model.h"
#include "estimators/pose2.h"
#include "estimators/odometry_driven_estimator.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {

struct GaussianPose {
  Pose2 mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// R(α) of Eq 4.5: takes coordinates into a frame rotated by α.
Eigen::Matrix3d frame_rotation(double alpha_rad);
// Eq 4.9: the covariance seen from a frame rotated by α, R(α)·C·R(−α).
Eigen::Matrix3d rotate_covariance(const Eigen::Matrix3d& covariance, double alpha_rad);
// Eq 4.10-4.11: the error a short move adds, diag(kR·s, 0, kθ·|Δθ| + kD·s) in
// the frame of the motion, taken to the map frame: R(−θ)·C·R(θ) with θ the
// direction of motion.
Eigen::Matrix3d motion_noise_covariance(const OdometryErrorModel& model, double distance_m, double turned_rad,
                                        double direction_rad);
// The report's own covariance of (Δs, Δθ) (a bridged gap's) in the map
// frame, for a motion in the direction θ + α: Δs's variance along that
// direction as in Eq 4.10-4.11, Δθ's on the heading, and their covariance
// between the two.
Eigen::Matrix3d added_motion_covariance(const IncrementVariance& added, double direction_rad);
// Eq 4.16 for motion Δs in the direction θ + α: ∂f/∂(x, y, θ) at the mean.
Eigen::Matrix3d exact_motion_jacobian(double heading_rad, double distance_m, double alpha_rad = 0.0);
// Eq 4.19: C' = F·C·Fᵀ + R(−θ)·diag(kR·s, 0, kθ·|Δθ| + kD·s)·R(θ), the mean
// moved as in Eq 3-7, plus the increment's added covariance when it has
// one. The result is symmetrized.
GaussianPose propagate(const GaussianPose& pose, const OdometryIncrement& increment, const OdometryErrorModel& model);

// The error ellipse of a 2×2 position covariance holding `confidence` of the
// probability: semi-axes √(λ·χ²₂(confidence)), χ²₂(p) = −2·ln(1 − p), and the
// direction of the major axis in (-π/2, π/2].
struct ErrorEllipse {
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double orientation_rad = 0.0;
};
ErrorEllipse error_ellipse(const Eigen::Matrix2d& covariance_xy, double confidence);

// The Gaussian pose as an estimator: Eq 4.19 for every encoder increment.
class GaussianPoseEstimator final : public OdometryDrivenEstimator {
 public:
  GaussianPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                        OdometryCorrection correction, GaussianPose start);
  Pose2 pose_map_base() const override { return pose_.mean; }
  std::optional<Eigen::Matrix3d> covariance_map() const override { return pose_.covariance; }
  const GaussianPose& gaussian() const { return pose_; }

 private:
  void on_increment(const OdometryIncrement& step) override;

  OdometryErrorModel model_;
  GaussianPose pose_;
};

}  // namespace driftlab
