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
