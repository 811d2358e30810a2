// SPDX-License-Identifier: Apache-2.0
#include "estimators/gaussian_pose.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "tests/covariance_soak.h"

namespace driftlab {
namespace {

const OdometryErrorModel kModel{1e-4, 2e-3, 5e-4};

TEST(GaussianPose, InitialCovarianceOfAShortMoveIsEq411) {
  // R(−θ)·diag(kR·s, 0, kθ·|α| + kD·s)·R(θ) written out in Eq 4.11.
  const double theta = 0.7, s = 0.3, turn = -0.2;
  const Eigen::Matrix3d C = motion_noise_covariance(kModel, s, turn, theta);
  const double a = kModel.k_range_m2_per_m * s, c = std::cos(theta), sn = std::sin(theta);
  EXPECT_NEAR(C(0, 0), a * c * c, 1e-18);
  EXPECT_NEAR(C(0, 1), a * sn * c, 1e-18);
  EXPECT_NEAR(C(1, 1), a * sn * sn, 1e-18);
  EXPECT_NEAR(C(2, 2), kModel.k_turn_rad2_per_rad * 0.2 + kModel.k_drift_rad2_per_m * s, 1e-18);
  EXPECT_EQ(C(0, 2), 0.0);
  // The same through Eq 4.9's rotation of the robot-frame covariance.
  Eigen::Matrix3d robot_frame = Eigen::Matrix3d::Zero();
  robot_frame(0, 0) = a;
  robot_frame(2, 2) = C(2, 2);
  EXPECT_LT((rotate_covariance(robot_frame, -theta) - C).norm(), 1e-18);
}

TEST(GaussianPose, RotationMatrixIsEq45AndItsInverseIsItsTranspose) {
  const Eigen::Matrix3d R = frame_rotation(0.4);
  EXPECT_NEAR(R(0, 1), std::sin(0.4), 1e-16);
  EXPECT_NEAR(R(1, 0), -std::sin(0.4), 1e-16);
  EXPECT_LT((R.transpose() - frame_rotation(-0.4)).norm(), 1e-16);  // Eq 4.6
}

TEST(GaussianPose, PropagationIsTheJacobianProductPlusTheMotionNoise) {
  // Eq 4.19 against F·C·Fᵀ + Q built from Eq 4.16 and Eq 4.11 as matrices.
  Eigen::Matrix3d A;
  A << 0.3, 0.1, -0.2, 0.05, 0.2, 0.1, 0.0, -0.1, 0.4;
  const GaussianPose start{{1.0, -2.0, 2.5}, 0.01 * A * A.transpose()};
  const OdometryIncrement step{0.25, -0.1, 0.05};
  const GaussianPose next = propagate(start, step, kModel);
  const Eigen::Matrix3d F = exact_motion_jacobian(start.mean.theta_rad, step.delta_s_m, step.alpha_rad);
  const Eigen::Matrix3d expected =
      F * start.covariance * F.transpose() +
      motion_noise_covariance(kModel, step.delta_s_m, step.delta_theta_rad, start.mean.theta_rad + step.alpha_rad);
  EXPECT_LT((next.covariance - expected).norm(), 1e-16);
  EXPECT_EQ(next.covariance, next.covariance.transpose());
  EXPECT_NEAR(next.mean.x_m, 1.0 + 0.25 * std::cos(2.55), 1e-15);
  EXPECT_NEAR(next.mean.theta_rad, 2.4, 1e-15);
}

// A bridged gap's increment carries a covariance of (Δs, Δθ): Eq 4.19 adds
// J·C·Jᵀ with J = ∂(x, y, θ)/∂(Δs, Δθ) = [[cos, 0], [sin, 0], [0, 1]] at the
// direction of motion, to the bit of the same product written as matrices;
// an increment without one propagates exactly as before.
TEST(GaussianPose, AnIncrementsAddedCovarianceIsAddedThroughTheMotionsJacobian) {
  Eigen::Matrix3d A;
  A << 0.3, 0.1, -0.2, 0.05, 0.2, 0.1, 0.0, -0.1, 0.4;
  const GaussianPose start{{1.0, -2.0, 2.5}, 0.01 * A * A.transpose()};
  const IncrementVariance added{4e-4, 9e-4, -3e-4};
  const OdometryIncrement plain{0.25, -0.1, 0.05};
  const OdometryIncrement bridged{0.25, -0.1, 0.05, added};
  const double direction = start.mean.theta_rad + plain.alpha_rad;
  Eigen::Matrix<double, 3, 2> J;
  J << std::cos(direction), 0.0, std::sin(direction), 0.0, 0.0, 1.0;
  Eigen::Matrix2d C;
  C << added.s_m2, added.s_theta_m_rad, added.s_theta_m_rad, added.theta_rad2;
  const Eigen::Matrix3d expected = propagate(start, plain, kModel).covariance + J * C * J.transpose();
  const GaussianPose next = propagate(start, bridged, kModel);
  EXPECT_LT((next.covariance - expected).norm(), 1e-18);
  EXPECT_EQ(next.covariance, next.covariance.transpose());
  EXPECT_EQ(next.mean.x_m, propagate(start, plain, kModel).mean.x_m);  // the mean does not move for it
  // The straight move of a zero model: var x is the added variance, exactly.
  const GaussianPose moved = propagate({}, {0.5, 0.0, 0.0, {2.5e-3, 0.0, 0.0}}, OdometryErrorModel{0.0, 0.0, 0.0});
  EXPECT_EQ(moved.covariance(0, 0), 2.5e-3);
  EXPECT_EQ(moved.covariance(1, 1), 0.0);
}

// The systematic correction carries the added covariance through its own
// linear map: Δs' = a·Δs, Δθ' = b·Δθ + d·Δs'.
TEST(GaussianPose, TheCorrectionCarriesAnIncrementsAddedCovarianceThroughItsLinearMap) {
  const OdometryCorrection correction{1.02, 0.97, 0.004};
  const IncrementVariance added{4e-4, 9e-4, -3e-4};
  const OdometryIncrement raw{0.25, -0.1, 0.0, added};
  const OdometryIncrement corrected = corrected_increment(raw, correction);
  Eigen::Matrix2d J, C;
  J << correction.distance_scale, 0.0, correction.drift_rad_per_m * correction.distance_scale, correction.turn_scale;
  C << added.s_m2, added.s_theta_m_rad, added.s_theta_m_rad, added.theta_rad2;
  const Eigen::Matrix2d expected = J * C * J.transpose();
  EXPECT_NEAR(corrected.added.s_m2, expected(0, 0), 1e-15 * expected(0, 0));
  EXPECT_NEAR(corrected.added.s_theta_m_rad, expected(0, 1), 1e-15 * std::abs(expected(0, 1)));
  EXPECT_NEAR(corrected.added.theta_rad2, expected(1, 1), 1e-15 * expected(1, 1));
  EXPECT_TRUE(corrected_increment({0.25, -0.1, 0.0}, correction).added.is_zero());
}

TEST(GaussianPose, RangeVarianceAfterTwoMetresIsTwiceThatAfterOne) {
  // Straight along x with range error only: var(x) = kR·s exactly (Eq 1-7).
  const OdometryErrorModel range_only{1e-4, 0.0, 0.0};
  GaussianPose pose;
  for (int i = 0; i < 100; ++i) pose = propagate(pose, {0.01, 0.0, 0.0}, range_only);
  const double after_one = pose.covariance(0, 0);
  for (int i = 0; i < 100; ++i) pose = propagate(pose, {0.01, 0.0, 0.0}, range_only);
  EXPECT_NEAR(after_one, 1e-4, 1e-15);
  EXPECT_NEAR(pose.covariance(0, 0) / after_one, 2.0, 1e-12);
  EXPECT_NEAR(std::sqrt(pose.covariance(0, 0) / after_one), std::sqrt(2.0), 1e-12);
}

TEST(GaussianPose, OutAndBackUndoesTheHeadingInducedPositionError) {
  // §4.2.2: zero position covariance, large heading covariance; exact motion
  // 1 m out, an exact 180° turn, 1 m back: the position covariance is zero again.
  const OdometryErrorModel exact{0.0, 0.0, 0.0};
  GaussianPose pose{{0.0, 0.0, 0.3}, Eigen::Matrix3d::Zero()};
  pose.covariance(2, 2) = 0.25;
  for (int i = 0; i < 100; ++i) pose = propagate(pose, {0.01, 0.0, 0.0}, exact);
  const double position_variance = pose.covariance.topLeftCorner(2, 2).trace();
  EXPECT_NEAR(position_variance, 0.25, 1e-12);  // s²·σθ² = 1 m²·0.25
  pose = propagate(pose, {0.0, M_PI, 0.0}, exact);
  for (int i = 0; i < 100; ++i) pose = propagate(pose, {0.01, 0.0, 0.0}, exact);
  EXPECT_NEAR(pose.mean.x_m, 0.0, 1e-12);
  const double largest_position_term = pose.covariance.topLeftCorner(2, 3).cwiseAbs().maxCoeff();
  EXPECT_LT(largest_position_term, 1e-12);
  EXPECT_DOUBLE_EQ(pose.covariance(2, 2), 0.25);  // exact motion leaves the heading variance alone
}

TEST(GaussianPose, ErrorEllipseAxesAndOrientation) {
  Eigen::Matrix2d C;
  C << 4.0, 0.0, 0.0, 1.0;
  const double k = std::sqrt(-2.0 * std::log(0.05));  // √χ²₂(95%) = 2.4477
  ErrorEllipse e = error_ellipse(C, 0.95);
  EXPECT_NEAR(e.semi_major_m, 2.0 * k, 1e-12);
  EXPECT_NEAR(e.semi_minor_m, 1.0 * k, 1e-12);
  EXPECT_NEAR(e.orientation_rad, 0.0, 1e-12);
  // The same covariance turned by 30° (Eq 4.9 on the x-y block).
  const Eigen::Matrix3d C3 = rotate_covariance(
      (Eigen::Matrix3d() << 4.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0).finished(), -M_PI / 6.0);
  e = error_ellipse(C3.topLeftCorner<2, 2>(), 0.95);
  EXPECT_NEAR(e.orientation_rad, M_PI / 6.0, 1e-12);
  EXPECT_NEAR(e.semi_major_m, 2.0 * k, 1e-12);
}

TEST(GaussianPoseEstimator, FollowsTheTicksAndGrowsItsCovariance) {
  DiffDriveGeometry g;
  g.wheel_radius_m = 0.5 / M_PI;  // 1 m per revolution, 1 mm per tick
  g.ticks_per_wheel_rev = 1000.0;
  g.wheel_separation_m = 0.5;
  GaussianPoseEstimator estimator("gaussian", g, kModel, {}, {});
  for (int i = 0; i <= 100; ++i) estimator.on_encoder({0.01 * i, 10 * i, 10 * i});  // 1 m straight
  EXPECT_NEAR(estimator.pose_map_base().x_m, 1.0, 1e-12);
  const Eigen::Matrix3d C = *estimator.covariance_map();
  EXPECT_NEAR(C(0, 0), kModel.k_range_m2_per_m * 1.0, 1e-15);
  EXPECT_NEAR(C(2, 2), kModel.k_drift_rad2_per_m * 1.0, 1e-15);
  // var(y) = Σ (remaining distance)²·kD·Δs ≈ kD·s³/3 for drift spread along the way.
  EXPECT_NEAR(C(1, 1), kModel.k_drift_rad2_per_m / 3.0, 0.02 * kModel.k_drift_rad2_per_m / 3.0);
}

}  // namespace
}  // namespace driftlab

namespace driftlab {
namespace {

// Ten million steps from a zero covariance: drives, reversals, turns in place
// and zero-length steps, in runs of a random length. The covariance must stay
// exactly symmetric (propagate writes both halves from one value) and positive
// semi-definite up to rounding: its smallest eigenvalue no lower than −1e-12
// of its largest, checked every 1000 steps.
TEST(GaussianPose, TenMillionUpdatesKeepTheCovarianceSymmetricAndPositiveSemiDefinite) {
  OdometryErrorModel model;
  model.k_range_m2_per_m = 1e-6;
  model.k_turn_rad2_per_rad = 6e-6;
  model.k_drift_rad2_per_m = 3.5e-5;
  GaussianPose pose{{0.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()};
  const testing::CovarianceSoakResult soak = testing::soak_covariance(
      10'000'000, RandomStream(9, "covariance_soak"),
      [&](const OdometryIncrement& step, long) { pose = propagate(pose, step, model); },
      [&] { return pose.covariance; });
  EXPECT_EQ(soak.checks, 10000);
  std::printf("[ figure ] 10M updates: smallest eigenvalue over largest, worst %.3g\n", soak.worst_ratio);
}

}  // namespace
}  // namespace driftlab
