// SPDX-License-Identifier: Apache-2.0
// The Gaussian pose with systematic errors in its state: its Jacobian
// against finite differences of the motion it linearizes, the exact
// covariances a constant scale or drift error gives on a straight drive, and
// the plain Gaussian pose again when the prior is zero.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "estimators/augmented_gaussian_pose.h"

namespace driftlab {
namespace {

// The motion the augmented state undergoes (the header's): the corrected
// increment off by (ε_s, ε_θ, ε_δ).
Eigen::Matrix<double, 6, 1> move(const Eigen::Matrix<double, 6, 1>& x, const OdometryIncrement& d) {
  Eigen::Matrix<double, 6, 1> y = x;
  const double travel = (1.0 + x[3]) * d.delta_s_m;
  y[0] += travel * std::cos(x[2] + d.alpha_rad);
  y[1] += travel * std::sin(x[2] + d.alpha_rad);
  y[2] += (1.0 + x[4]) * d.delta_theta_rad + x[5] * d.delta_s_m;
  return y;
}

TEST(AugmentedGaussianPose, ItsJacobianIsTheMotionsByFiniteDifferences) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const OdometryIncrement d{0.2 * u(random), 0.3 * u(random), 0.1 * u(random)};
    Eigen::Matrix<double, 6, 1> x;
    x << u(random), u(random), 3.0 * u(random), 0.0, 0.0, 0.0;  // about ε = 0, where F is taken
    const Matrix6d F = augmented_motion_jacobian(x[2], d);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> plus = x, minus = x;
      plus[j] += h;
      minus[j] -= h;
      const Eigen::Matrix<double, 6, 1> column = (move(plus, d) - move(minus, d)) / (2.0 * h);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(F(i, j), column[i], 1e-8) << "row " << i << ", column " << j << ", trial " << trial;
    }
  }
}

// With no prior and no walk, it is the plain Gaussian pose (Eq 4.19), to rounding.
TEST(AugmentedGaussianPose, WithoutAPriorItIsThePlainGaussianPose) {
  const OdometryErrorModel model{2e-6, 1e-5, 4e-5};
  GaussianPose plain{{0.5, -0.2, 0.3}, Eigen::Matrix3d::Identity() * 1e-4};
  AugmentedGaussianPose augmented = augmented_start(plain, {});
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int step = 0; step < 1000; ++step) {
    const OdometryIncrement d{0.004 + 0.004 * u(random), 0.01 * u(random), 0.0};
    plain = propagate(plain, d, model);
    augmented = propagate_augmented(augmented, d, model, {});
  }
  EXPECT_EQ(augmented.mean.x_m, plain.mean.x_m);
  EXPECT_EQ(augmented.mean.theta_rad, plain.mean.theta_rad);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(augmented.covariance(i, j), plain.covariance(i, j), 1e-12 * plain.covariance.norm());
  }
  EXPECT_EQ((augmented.covariance.bottomRightCorner<3, 3>().norm()), 0.0);
}

// A straight drive of N steps of Δs along x from an exact start, no random
// error: a scale error ε_s ~ N(0, σ²) moves the end by ε_s·NΔs, variance
// (σ·NΔs)²; a drift ε_δ ~ N(0, σ²) turns the heading by ε_δ·NΔs and, as each
// step goes along the heading before it, moves y by ε_δ·Δs²·N(N−1)/2.
TEST(AugmentedGaussianPose, AConstantErrorGivesTheCovarianceOfTheDistanceItself) {
  const int n = 500;
  const double ds = 0.01, sigma_s = 0.01, sigma_d = 0.002;
  SystematicErrorPrior prior;
  prior.distance_scale_sigma = sigma_s;
  prior.drift_sigma_rad_per_m = sigma_d;
  AugmentedGaussianPose pose = augmented_start({}, prior);
  for (int i = 0; i < n; ++i) pose = propagate_augmented(pose, {ds, 0.0, 0.0}, OdometryErrorModel{}, prior);
  const double length = n * ds, y_per_drift = ds * ds * n * (n - 1) / 2.0;
  EXPECT_NEAR(pose.covariance(0, 0), sigma_s * sigma_s * length * length, 1e-15);
  EXPECT_NEAR(pose.covariance(2, 2), sigma_d * sigma_d * length * length, 1e-15);
  EXPECT_NEAR(pose.covariance(1, 1), sigma_d * sigma_d * y_per_drift * y_per_drift, 1e-15);
  EXPECT_NEAR(pose.covariance(1, 2), sigma_d * sigma_d * y_per_drift * length, 1e-15);
  EXPECT_NEAR(pose.covariance(0, 3), sigma_s * sigma_s * length, 1e-15);  // the end is correlated with ε_s itself
  EXPECT_EQ(pose.covariance(3, 3), sigma_s * sigma_s);                     // odometry alone never learns it
  // A random walk lets it grow: w per metre adds w·L to ε_s's variance.
  prior.distance_scale_walk_per_m = 1e-6;
  AugmentedGaussianPose walking = augmented_start({}, prior);
  for (int i = 0; i < n; ++i) walking = propagate_augmented(walking, {ds, 0.0, 0.0}, OdometryErrorModel{}, prior);
  EXPECT_NEAR(walking.covariance(3, 3), sigma_s * sigma_s + 1e-6 * length, 1e-15);
}

}  // namespace
}  // namespace driftlab
