// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory_metrics.h"

#include <cmath>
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

TEST(TrajectoryMetrics, RefusesTrajectoriesSampledDifferently) {
  EXPECT_THROW(compute_trajectory_metrics(straight_line(1.0), straight_line(2.0)), std::invalid_argument);
  Trajectory shifted = straight_line(1.0);
  shifted[3].t_s += 0.01;
  EXPECT_THROW(compute_trajectory_metrics(straight_line(1.0), shifted), std::invalid_argument);
  EXPECT_THROW(compute_trajectory_metrics({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace driftlab
