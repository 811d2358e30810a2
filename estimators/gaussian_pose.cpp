// SPDX-License-Identifier: Apache-2.0
#include "estimators/gaussian_pose.h"

#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

namespace driftlab {

Eigen::Matrix3d frame_rotation(double alpha_rad) {
  const double c = std::cos(alpha_rad), s = std::sin(alpha_rad);
  Eigen::Matrix3d R;
  R << c, s, 0, -s, c, 0, 0, 0, 1;
  return R;
}

Eigen::Matrix3d rotate_covariance(const Eigen::Matrix3d& covariance, double alpha_rad) {
  return frame_rotation(alpha_rad) * covariance * frame_rotation(-alpha_rad);
}

Eigen::Matrix3d motion_noise_covariance(const OdometryErrorModel& model, double distance_m, double turned_rad,
                                        double direction_rad) {
  // Written out: R(−θ)·diag(a, 0, b)·R(θ) has a·(cos², cos·sin, sin²) in the x-y block.
  const double a = model.range_variance_m2(distance_m);
  const double c = std::cos(direction_rad), s = std::sin(direction_rad);
  Eigen::Matrix3d Q;
  Q << a * c * c, a * c * s, 0, a * c * s, a * s * s, 0, 0, 0, model.heading_variance_rad2(distance_m, turned_rad);
  return Q;
}

Eigen::Matrix3d added_motion_covariance(const IncrementVariance& added, double direction_rad) {
  // (dx, dy, dθ) = (cos·dΔs, sin·dΔs, dΔθ), so the covariance is J·C·Jᵀ with J = [[cos, 0], [sin, 0], [0, 1]].
  const double c = std::cos(direction_rad), s = std::sin(direction_rad);
  const double a = added.s_m2, k = added.s_theta_m_rad;
  Eigen::Matrix3d Q;
  Q << a * c * c, a * c * s, k * c, a * c * s, a * s * s, k * s, k * c, k * s, added.theta_rad2;
  return Q;
}

Eigen::Matrix3d exact_motion_jacobian(double heading_rad, double distance_m, double alpha_rad) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -distance_m * std::sin(heading_rad + alpha_rad);
  F(1, 2) = distance_m * std::cos(heading_rad + alpha_rad);
  return F;
}

GaussianPose propagate(const GaussianPose& pose, const OdometryIncrement& increment, const OdometryErrorModel& model) {
  const double direction = pose.mean.theta_rad + increment.alpha_rad;
  const double c = std::cos(direction), s = std::sin(direction);
  const double ds = increment.delta_s_m;
  GaussianPose next;
  next.mean = {pose.mean.x_m + ds * c, pose.mean.y_m + ds * s, wrap_angle(pose.mean.theta_rad + increment.delta_theta_rad)};
  // F·C·Fᵀ with F = I + [0 0 −Δs·sin; 0 0 Δs·cos; 0 0 0] (Eq 4.16), expanded:
  // the hot path of every Gaussian estimator.
  const Eigen::Matrix3d& C = pose.covariance;
  const double fx = -ds * s, fy = ds * c;
  Eigen::Matrix3d P;
  const double cxt = C(0, 2) + fx * C(2, 2), cyt = C(1, 2) + fy * C(2, 2);
  P(0, 0) = C(0, 0) + 2.0 * fx * C(0, 2) + fx * fx * C(2, 2);
  P(1, 1) = C(1, 1) + 2.0 * fy * C(1, 2) + fy * fy * C(2, 2);
  P(0, 1) = P(1, 0) = C(0, 1) + fx * C(1, 2) + fy * C(0, 2) + fx * fy * C(2, 2);
  P(0, 2) = P(2, 0) = cxt;
  P(1, 2) = P(2, 1) = cyt;
  P(2, 2) = C(2, 2);
  // Eq 4.10-4.11's added error, with the amounts moved and turned.
  const double range_var = model.range_variance_m2(ds);
  P(0, 0) += range_var * c * c;
  P(1, 1) += range_var * s * s;
  P(0, 1) += range_var * c * s;
  P(1, 0) = P(0, 1);
  P(2, 2) += model.heading_variance_rad2(ds, increment.delta_theta_rad);
  if (!increment.added.is_zero()) P += added_motion_covariance(increment.added, direction);
  next.covariance = P;
  return next;
}

ErrorEllipse error_ellipse(const Eigen::Matrix2d& covariance_xy, double confidence) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(0.5 * (covariance_xy + covariance_xy.transpose()));
  const double scale = -2.0 * std::log(1.0 - confidence);  // χ²₂ quantile
  ErrorEllipse ellipse;
  ellipse.semi_major_m = std::sqrt(std::max(0.0, eigen.eigenvalues()(1)) * scale);
  ellipse.semi_minor_m = std::sqrt(std::max(0.0, eigen.eigenvalues()(0)) * scale);
  const Eigen::Vector2d major = eigen.eigenvectors().col(1);
  ellipse.orientation_rad = std::atan(major.y() / major.x());
  if (!std::isfinite(ellipse.orientation_rad)) ellipse.orientation_rad = M_PI / 2.0;
  return ellipse;
}

GaussianPoseEstimator::GaussianPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                             OdometryCorrection correction, GaussianPose start)
    : OdometryDrivenEstimator(std::move(name), geometry, correction), model_(model), pose_(start) {}

void GaussianPoseEstimator::on_increment(const OdometryIncrement& step) { pose_ = propagate(pose_, step, model_); }

}  // namespace driftlab
