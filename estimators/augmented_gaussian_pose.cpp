// SPDX-License-Identifier: Apache-2.0
#include "estimators/augmented_gaussian_pose.h"

#include <cmath>
#include <utility>

namespace driftlab {

AugmentedGaussianPose augmented_start(const GaussianPose& start, const SystematicErrorPrior& prior) {
  AugmentedGaussianPose pose;
  pose.mean = start.mean;
  pose.covariance.topLeftCorner<3, 3>() = start.covariance;
  pose.covariance(3, 3) = prior.distance_scale_sigma * prior.distance_scale_sigma;
  pose.covariance(4, 4) = prior.turn_scale_sigma * prior.turn_scale_sigma;
  pose.covariance(5, 5) = prior.drift_sigma_rad_per_m * prior.drift_sigma_rad_per_m;
  return pose;
}

Matrix6d augmented_motion_jacobian(double heading_rad, const OdometryIncrement& increment) {
  const double direction = heading_rad + increment.alpha_rad;
  const double ds = increment.delta_s_m;
  Matrix6d F = Matrix6d::Identity();
  F.topLeftCorner<3, 3>() = exact_motion_jacobian(heading_rad, ds, increment.alpha_rad);  // Eq 4.16
  F(0, 3) = ds * std::cos(direction);  // ∂x'/∂ε_s
  F(1, 3) = ds * std::sin(direction);  // ∂y'/∂ε_s
  F(2, 4) = increment.delta_theta_rad;  // ∂θ'/∂ε_θ
  F(2, 5) = ds;                         // ∂θ'/∂ε_δ
  return F;
}

AugmentedGaussianPose propagate_augmented(const AugmentedGaussianPose& pose, const OdometryIncrement& increment,
                                          const OdometryErrorModel& model, const SystematicErrorPrior& prior) {
  const Matrix6d F = augmented_motion_jacobian(pose.mean.theta_rad, increment);
  Matrix6d Q = Matrix6d::Zero();
  // Eq 4.10-4.11's added error of the move, as propagate() adds it.
  Q.topLeftCorner<3, 3>() = motion_noise_covariance(model, increment.delta_s_m, increment.delta_theta_rad,
                                                    pose.mean.theta_rad + increment.alpha_rad);
  if (!increment.added.is_zero()) {
    Q.topLeftCorner<3, 3>() += added_motion_covariance(increment.added, pose.mean.theta_rad + increment.alpha_rad);
  }
  const double travelled = std::abs(increment.delta_s_m), turned = std::abs(increment.delta_theta_rad);
  Q(3, 3) = prior.distance_scale_walk_per_m * travelled;
  Q(4, 4) = prior.turn_scale_walk_per_rad * turned;
  Q(5, 5) = prior.drift_walk_rad2_per_m3 * travelled;
  AugmentedGaussianPose next;
  next.mean = propagate(GaussianPose{pose.mean, Eigen::Matrix3d::Zero()}, increment, model).mean;
  const Matrix6d P = F * pose.covariance * F.transpose() + Q;
  next.covariance = 0.5 * (P + P.transpose());
  return next;
}

AugmentedGaussianPoseEstimator::AugmentedGaussianPoseEstimator(std::string name, DiffDriveGeometry geometry,
                                                               OdometryErrorModel model, OdometryCorrection correction,
                                                               SystematicErrorPrior prior, GaussianPose start)
    : OdometryDrivenEstimator(std::move(name), geometry, correction),
      model_(model),
      prior_(prior),
      pose_(augmented_start(start, prior)) {}

void AugmentedGaussianPoseEstimator::on_increment(const OdometryIncrement& step) {
  pose_ = propagate_augmented(pose_, step, model_, prior_);
}

}  // namespace driftlab
