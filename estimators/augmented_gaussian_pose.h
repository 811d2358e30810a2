// SPDX-License-Identifier: Apache-2.0
// The Gaussian pose of §4 with the systematic error the calibration may
// still hold carried in its state: (x, y, θ, ε_s, ε_θ, ε_δ), where the
// robot's true motion is the corrected one (§1.4.6) off by
//   travel  Δs' = (1 + ε_s)·Δs
//   turn    Δθ' = (1 + ε_θ)·Δθ + ε_δ·Δs
// ε_s and ε_θ relative errors of the distance and turn scales, ε_δ a heading
// drift per corrected metre. A calibration on one floor is off on another
// (a load, worn tyres, carpet), by an amount nobody measured: ε is unknown
// but constant, with zero mean and a prior covariance, and may wander as a
// random walk. Odometry alone never observes it (its mean stays 0), but its
// uncertainty enters the pose's: along the track it grows with the distance
// itself, not its square root, which is what a systematic error does and
// Eq 4.19's noise alone cannot say. Eq 4.19 extended to the augmented state
// (docs/model.md, "The augmented Gaussian pose"):
//   P' = F·P·Fᵀ + blockdiag(R(−θ)·diag(kR·s, 0, kθ·|Δθ| + kD·s)·R(θ) + Q_u, Q_ε)
//   F  = [[F_pose, F_ε], [0, I]],  F_pose Eq 4.16's,
//   F_ε = [[Δs·cos(θ+α), 0, 0], [Δs·sin(θ+α), 0, 0], [0, Δθ, Δs]],
//   Q_ε = diag(w_s·s, w_θ·|Δθ|, w_δ·s), the random walk's,
//   Q_u the increment's own added covariance (added_motion_covariance).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "estimators/gaussian_pose.h"
#include "estimators/odometry_driven_estimator.h"
#include "estimators/systematic_error_prior.h"

namespace driftlab {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct AugmentedGaussianPose {
  Pose2 mean;  // ε's mean is 0 and stays so
  Matrix6d covariance = Matrix6d::Zero();
};

// The start: the pose's covariance, ε's prior, uncorrelated.
AugmentedGaussianPose augmented_start(const GaussianPose& start, const SystematicErrorPrior& prior);

// F of the header comment: ∂(x', y', θ', ε')/∂(x, y, θ, ε) at ε = 0.
Matrix6d augmented_motion_jacobian(double heading_rad, const OdometryIncrement& increment);

// One corrected increment: the mean moved as propagate() moves it, the
// covariance by the extended Eq 4.19; symmetrized.
AugmentedGaussianPose propagate_augmented(const AugmentedGaussianPose& pose, const OdometryIncrement& increment,
                                          const OdometryErrorModel& model, const SystematicErrorPrior& prior);

// `type: gaussian` with `systematic_prior:`: the estimate is the pose and its
// 3×3 block; ε stays inside.
class AugmentedGaussianPoseEstimator final : public OdometryDrivenEstimator {
 public:
  AugmentedGaussianPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                 OdometryCorrection correction, SystematicErrorPrior prior, GaussianPose start);
  Pose2 pose_map_base() const override { return pose_.mean; }
  std::optional<Eigen::Matrix3d> covariance_map() const override { return Eigen::Matrix3d(pose_.covariance.topLeftCorner<3, 3>()); }
  const AugmentedGaussianPose& augmented() const { return pose_; }

 private:
  void on_increment(const OdometryIncrement& step) override;

  OdometryErrorModel model_;
  SystematicErrorPrior prior_;
  AugmentedGaussianPose pose_;
};

}  // namespace driftlab
