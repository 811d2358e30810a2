// SPDX-License-Identifier: Apache-2.0
// The replay path alone: this test links the log layer (and what it stands
// on) but neither the physics nor the renderer, so it builds and runs where
// Bullet and OSMesa are not installed. It replays a robot's ticks against its
// truth and finds the estimates the notes' odometry gives.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/logs/log_replay.h"
#include "sim/model/robot_description.h"

namespace driftlab {
namespace {

std::string source_path(const std::string& relative) { return std::string(DRIFTLAB_SOURCE_DIR) + "/" + relative; }

TEST(ReplayWithoutSimulator, DeadReckoningOfEqualTicksFollowsAStraightTruthExactly) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("driftlab_replay_without_simulator_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const DiffDriveGeometry geometry = load_robot(source_path("robots/pioneer3dx.urdf")).nominal_geometry();
  // Both wheels turn 100 ticks every 10 ms for 2 s: straight ahead along x.
  std::ofstream ticks(dir / "ticks.csv"), truth(dir / "truth.csv");
  char line[128];
  for (int i = 0; i <= 200; ++i) {
    const std::int64_t count = 100 * i;
    std::snprintf(line, sizeof line, "%.2f %lld %lld\n", 0.01 * i, static_cast<long long>(count),
                  static_cast<long long>(count));
    ticks << line;
    std::snprintf(line, sizeof line, "%.2f %.17g 0 0\n", 0.01 * i, geometry.ticks_to_metres(count));
    truth << line;
  }
  ticks.close();
  truth.close();
  std::ofstream(dir / "replay.yaml") << "robot: " << source_path("robots/pioneer3dx.urdf") << "\n"
                                     << "odometry: {file: ticks.csv, format: ticks}\n"
                                     << "truth: {file: truth.csv, format: plain}\n"
                                     << "estimators:\n  dead_reckoning: {}\n"
                                     << "  gaussian: {error_model: {k_range_m2_per_m: 1e-4, k_turn_rad2_per_rad: 1e-4, "
                                        "k_drift_rad2_per_m: 1e-4}}\n";
  const RunResult result = replay_log(load_replay_config((dir / "replay.yaml").string()));
  std::filesystem::remove_all(dir);

  ASSERT_EQ(result.estimates.size(), 2u);
  EXPECT_EQ(result.records, 21u);  // every 0.1 s of the 2 s, both ends included
  const TimedPose& last = result.estimates[0].trajectory.back();
  EXPECT_DOUBLE_EQ(last.t_s, 2.0);
  EXPECT_NEAR(last.pose.x_m, geometry.ticks_to_metres(20000), 1e-12);
  EXPECT_EQ(last.pose.y_m, 0.0);
  EXPECT_EQ(last.pose.theta_rad, 0.0);
  EXPECT_LT(result.estimates[0].metrics.ate_rmse_m, 1e-12);
  // The Gaussian pose's mean moves the same; its covariance grows by kR per metre (Eq 4.19).
  EXPECT_NEAR(result.estimates[1].trajectory.back().pose.x_m, last.pose.x_m, 1e-12);
  EXPECT_NEAR(result.estimates[1].covariances.back()(0, 0), 1e-4 * last.pose.x_m, 1e-12);
}

}  // namespace
}  // namespace driftlab
