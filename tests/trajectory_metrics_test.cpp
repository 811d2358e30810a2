// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

// A straight run along x at 1 m/s, sampled every 0.1 s for `seconds`.
Trajectory straight_line(double seconds, double y_offset = 0.0, double heading = 0.0) {
  Trajectory trajectory;
  for (int i = 0; i <= static_cast<int>(std::round(seconds * 10)); ++i) {
    trajectory.push_back({0.1 * i, {0.1 * i, y_offset, heading}});
  }
  return trajectory;
}

TEST(TrajectoryMetrics, AConstantOffsetIsAllAbsoluteAndNoRelativeError) {
  const TrajectoryMetrics m = compute_trajectory_metrics(straight_line(10.0), straight_line(10.0, 0.3));
  EXPECT_NEAR(m.ate_rmse_m, 0.3, 1e-12);
  EXPECT_NEAR(m.final_position_error_m, 0.3, 1e-12);
  EXPECT_NEAR(m.max_position_error_m, 0.3, 1e-12);
  EXPECT_NEAR(m.rpe_trans_m_per_m, 0.0, 1e-12);
  EXPECT_NEAR(m.truth_path_length_m, 10.0, 1e-12);
}

TEST(TrajectoryMetrics, ConvergenceIsTheFirstSampleAfterWhichTheErrorStaysSmall) {
  // Lost by 2 m until 3 s, within bounds at 3.5 s, out again at 4 s (0.35 m),
  // then 0.1 m off for good: converged from 4.1 s, ATE over those samples 0.1.
  const Trajectory truth = straight_line(10.0);
  Trajectory estimate = straight_line(10.0, 0.1);
  for (TimedPose& p : estimate) {
    if (p.t_s < 3.0 - 1e-9) p.pose.y_m = 2.0;
  }
  estimate[40].pose.y_m = 0.35;
  const TrajectoryMetrics m = compute_trajectory_metrics(truth, estimate);
  EXPECT_EQ(m.converged, 1.0);
  EXPECT_NEAR(m.convergence_time_s, 4.1, 1e-12);
  EXPECT_NEAR(m.ate_after_convergence_m, 0.1, 1e-12);
}

TEST(TrajectoryMetrics, AHeadingOffByMoreThanTenDegreesHasNotConverged) {
  const TrajectoryMetrics m = compute_trajectory_metrics(straight_line(5.0), straight_line(5.0, 0.0, 0.18));
  EXPECT_EQ(m.converged, 0.0);  // 10.3°
  EXPECT_TRUE(std::isnan(m.convergence_time_s));
  EXPECT_TRUE(std::isnan(m.ate_after_convergence_m));
  const TrajectoryMetrics within = compute_trajectory_metrics(straight_line(5.0), straight_line(5.0, 0.29, 0.17));
  EXPECT_EQ(within.converged, 1.0);  // 9.7° and 0.29 m, from the first sample
  EXPECT_EQ(within.convergence_time_s, 0.0);
}

TEST(TrajectoryMetrics, ScaleErrorShowsAsRelativeErrorPerMetre) {
  // An estimate that reads 2% long: every metre of truth is 1.02 m estimated.
  Trajectory estimate = straight_line(10.0);
  for (auto& sample : estimate) sample.pose.x_m *= 1.02;
  const TrajectoryMetrics m = compute_trajectory_metrics(straight_line(10.0), estimate);
  EXPECT_NEAR(m.rpe_trans_m_per_m, 0.02, 1e-9);
  EXPECT_NEAR(m.final_position_error_m, 0.2, 1e-12);
  // ATE of a linearly growing error e_i = 0.002·i over i = 0..100.
  double sum = 0.0;
  for (int i = 0; i <= 100; ++i) sum += (0.002 * i) * (0.002 * i);
  EXPECT_NEAR(m.ate_rmse_m, std::sqrt(sum / 101.0), 1e-12);
}

TEST(TrajectoryMetrics, HeadingErrorIsWrappedAcrossPi) {
  const TrajectoryMetrics m =
      compute_trajectory_metrics(straight_line(2.0, 0.0, M_PI - 0.01), straight_line(2.0, 0.0, -M_PI + 0.01));
  EXPECT_NEAR(m.final_heading_error_rad, 0.02, 1e-12);
  EXPECT_NEAR(m.max_heading_error_rad, 0.02, 1e-12);
}

TEST(TrajectoryMetrics, RelativeErrorIsUndefinedBelowOneStretch) {
  const TrajectoryMetrics m = compute_trajectory_metrics(straight_line(0.5), straight_line(0.5));
  EXPECT_TRUE(std::isnan(m.rpe_trans_m_per_m));
  EXPECT_TRUE(std::isnan(m.rpe_rot_rad_per_m));
}

// Every sample with a covariance counts. The worst case (NEES +∞, outside
// the ellipse, counted as degenerate) is what a covariance earns that is not
// one, or that claims below the resolution (10 µm) what the error (over
// 0.1 mm) disproves; a claim below the resolution that the error bears out
// (a known start) is scored as if it claimed the resolution.
TEST(TrajectoryMetrics, NoSampleIsDroppedAndADegenerateCovarianceScoresTheWorstCase) {
  const Pose2 truth{1.0, 2.0, 0.3};
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Matrix3d good = Eigen::Vector3d(0.01, 0.02, 0.001).asDiagonal();
  EXPECT_NEAR(normalized_error_squared(truth, {1.1, 2.0, 0.3}, good), 1.0, 1e-12);  // 0.1² / 0.01
  // A known start: zero covariance, zero error (and a µm of jitter) score 0 and nearly 0.
  EXPECT_EQ(normalized_error_squared(truth, truth, Eigen::Matrix3d::Zero()), 0.0);
  EXPECT_NEAR(normalized_error_squared(truth, {1.0 + 4e-6, 2.0, 0.3}, Eigen::Matrix3d::Zero()), 0.16, 1e-9);  // (4 µm / 10 µm)²
  // Claimed certain, and wrong: by 0.5 m, by 0.2 mm, by a heading of 1 mrad; 1e-13 m² claimed is no better than 0.
  EXPECT_EQ(normalized_error_squared(truth, {1.5, 2.0, 0.3}, Eigen::Matrix3d::Identity() * 1e-13), inf);
  EXPECT_EQ(normalized_error_squared(truth, {1.0, 2.0002, 0.3}, Eigen::Matrix3d::Zero()), inf);
  EXPECT_EQ(normalized_error_squared(truth, {1.0, 2.0, 0.301}, Eigen::Vector3d(0.01, 0.01, 0.0).asDiagonal()), inf);
  // Samples on a line (x = y): off the line is degenerate, never 1e15; along it the NEES is finite.
  Eigen::Matrix3d line = Eigen::Matrix3d::Zero();
  line.topLeftCorner<2, 2>() << 0.01, 0.01, 0.01, 0.01;
  line(2, 2) = 1e-3;
  EXPECT_EQ(normalized_error_squared(truth, {1.05, 1.95, 0.3}, line), inf);
  EXPECT_NEAR(normalized_error_squared(truth, {1.05, 2.05, 0.3}, line), 0.05 * 0.05 * 2 / 0.02, 1e-6);
  // Not a covariance: NaN or ∞ in it, asymmetric, a negative variance.
  Eigen::Matrix3d bad = good;
  bad(0, 1) = std::nan("");
  EXPECT_EQ(normalized_error_squared(truth, truth, bad), inf);
  bad = good;
  bad(1, 1) = inf;
  EXPECT_EQ(normalized_error_squared(truth, truth, bad), inf);
  bad = good;
  bad(0, 1) = 0.001;
  EXPECT_EQ(normalized_error_squared(truth, truth, bad), inf);
  bad = good;
  bad(2, 2) = -0.001;
  EXPECT_EQ(normalized_error_squared(truth, truth, bad), inf);
  // 1e300 m off: under a covariance to match, a NEES of 1e300; under a sane one its square overflows.
  EXPECT_GT(normalized_error_squared(truth, {1e300, 2.0, 0.3}, Eigen::Matrix3d::Identity() * 1e300), 1e299);
  EXPECT_EQ(normalized_error_squared(truth, {1e300, 2.0, 0.3}, good), inf);

  // Over a run: an estimator that stays at the start claiming 1e-13 m² while
  // the robot drives 1 m fails in95 ≥ 0.9 and NEES ≤ 5 on every sample that moved.
  const Trajectory moving = straight_line(1.0);
  Trajectory standing;
  for (const TimedPose& sample : moving) standing.push_back({sample.t_s, {0.0, 0.0, 0.0}});
  const std::vector<Eigen::Matrix3d> claimed(moving.size(), Eigen::Matrix3d::Identity() * 1e-13);
  const TrajectoryMetrics stuck = compute_trajectory_metrics(moving, standing, claimed);
  EXPECT_EQ(stuck.degenerate_covariance_samples, 10.0);  // all but the first, at the start itself
  EXPECT_EQ(stuck.nees_mean, inf);
  EXPECT_EQ(stuck.in_95_ellipse_fraction, 1.0 / 11.0);
  // 1e300 m off: outside every time, never "100% inside", whether the covariance is huge too or sane.
  Trajectory far;
  for (const TimedPose& sample : moving) far.push_back({sample.t_s, {1e300, 0.0, 0.0}});
  const TrajectoryMetrics huge = compute_trajectory_metrics(moving, far, std::vector<Eigen::Matrix3d>(moving.size(), good * 1e298));
  EXPECT_EQ(huge.in_95_ellipse_fraction, 0.0);
  EXPECT_GT(huge.nees_mean, 1e300);
  EXPECT_EQ(huge.degenerate_covariance_samples, 0.0);
  const TrajectoryMetrics overflow = compute_trajectory_metrics(moving, far, std::vector<Eigen::Matrix3d>(moving.size(), good));
  EXPECT_EQ(overflow.in_95_ellipse_fraction, 0.0);
  EXPECT_EQ(overflow.degenerate_covariance_samples, 11.0);
  // A consistent estimate with a good covariance: none degenerate, every sample in the mean.
  const TrajectoryMetrics fine = compute_trajectory_metrics(moving, straight_line(1.0, 0.1), std::vector<Eigen::Matrix3d>(moving.size(), good));
  EXPECT_EQ(fine.degenerate_covariance_samples, 0.0);
  EXPECT_NEAR(fine.nees_mean, 0.5, 1e-12);  // 0.1² / 0.02
  // Without covariances there is nothing to count.
  EXPECT_TRUE(std::isnan(compute_trajectory_metrics(moving, standing).degenerate_covariance_samples));
}

TEST(TrajectoryMetrics, RefusesTrajectoriesSampledDifferently) {
  EXPECT_THROW(compute_trajectory_metrics(straight_line(1.0), straight_line(2.0)), std::invalid_argument);
  Trajectory shifted = straight_line(1.0);
  shifted[3].t_s += 0.01;
  EXPECT_THROW(compute_trajectory_metrics(straight_line(1.0), shifted), std::invalid_argument);
  EXPECT_THROW(compute_trajectory_metrics({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace driftlab
