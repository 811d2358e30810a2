// SPDX-License-Identifier: Apache-2.0
// Runs that go wrong end cleanly: a robot tipped over by a collision stops
// the run, which says so; a robot outside its map leaves localization with no
// possible pose, and the run still ends with finite estimates; and the soak
// scenario's short version holds its memory bound with nothing going NaN.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// The Pioneer carrying a payload on a mast: its centre of mass 0.6 m up.
std::string top_heavy_pioneer() {
  std::string urdf = read_file(source_path("robots/pioneer3dx.urdf"));
  const std::string com = "<origin xyz=\"-0.060 0 0.120\" rpy=\"0 0 0\"/>";
  urdf.replace(urdf.find(com), com.size(), "<origin xyz=\"-0.060 0 0.600\" rpy=\"0 0 0\"/>");
  return urdf;
}

TEST(Survival, ATopHeavyRobotDrivenIntoAWallTipsOverAndTheRunStopsThere) {
  TempDir dir;
  dir.write("top_heavy.urdf", top_heavy_pioneer());
  const std::string scenario = dir.write("tip.yaml",
                                         "name: tip\n"
                                         "world: " + source_path("worlds/room.yaml") + "\n"
                                         "robot: top_heavy.urdf\n"
                                         "duration_s: 20.0\n"
                                         "controller: {max_speed_m_s: 1.2, accel_m_s2: 20.0}\n"
                                         "commands: [{at: 0.1, speed: 1.2}]\n"
                                         "estimators: {dead_reckoning: {}}\n"
                                         "expect: {dead_reckoning: {ate_rmse_m: {max: 100}}}\n");
  const CommandResult run = run_driftlab("run " + scenario + " --out " + dir.path("run"));
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.out.find("FAILED the robot tipped over at t = "), std::string::npos) << run.out;
  const std::string metrics = read_file(dir.path("run/metrics.json"));
  EXPECT_NE(metrics.find("\"robot_tipped\": true"), std::string::npos);
  EXPECT_NE(metrics.find("\"passed\": false"), std::string::npos);
  EXPECT_NE(metrics.find("\"non_finite_records\": 0"), std::string::npos);

  const RunResult result = run_scenario(load_scenario(scenario));
  ASSERT_TRUE(result.robot_tipped);
  EXPECT_LT(result.sim_time_s, 10.0);  // it hit the wall within seconds, and nothing ran after
  EXPECT_EQ(result.truth.back().t_s, result.sim_time_s);  // the last record is the moment it tipped
}

TEST(Survival, ARobotOutsideItsMapRunsToTheEndWithFiniteEstimates) {
  // The office's floor goes on past its walls; the robot starts 5 m east of
  // the building, where every sample's sonar sees nothing the map explains.
  Scenario scenario = load_scenario(source_path("scenarios/corridor_tracking.yaml"), {},
                                    {parse_override("world=../worlds/office.yaml", "--set"),
                                     parse_override("start={x: 16.0, y: -8.0, theta: 0.0}", "--set"),
                                     parse_override("duration_s=20", "--set")});
  const RunResult result = run_scenario(scenario);
  EXPECT_FALSE(result.robot_tipped);
  EXPECT_NEAR(result.sim_time_s, 20.0, 1e-9);
  EXPECT_EQ(result.non_finite_records, 0u);
  bool underflowed = false;
  for (const RunEvent& event : result.events) underflowed = underflowed || event.what.find("underflowed") != std::string::npos;
  EXPECT_TRUE(underflowed);
  for (const EstimateResult& estimate : result.estimates) {
    SCOPED_TRACE(estimate.name);
    EXPECT_TRUE(std::isfinite(estimate.metrics.ate_rmse_m));
    EXPECT_TRUE(estimate.trajectory.back().pose.x_m > -20 && estimate.trajectory.back().pose.x_m < 40);
  }
}

TEST(Survival, TheSoakScenariosShortVersionHoldsItsMemoryBound) {
  // Under AddressSanitizer (the sanitized suite) freed blocks are held in a
  // quarantine of up to 256 MB to catch use after free, which resident memory
  // would measure instead of the program; without it the bound still means
  // something there. A build without ASan ignores the variable.
  ::setenv("ASAN_OPTIONS", "quarantine_size_mb=0", 1);
  TempDir dir;
  const CommandResult run = run_driftlab("run " + source_path("scenarios/soak.yaml") +
                                         " --set duration_s=1200 --set expect_memory.every_s=60"
                                         " --set expect_memory.after_s=300 --out " + dir.path("run"));
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("held memory: "), std::string::npos) << run.out;
  const std::string metrics = read_file(dir.path("run/metrics.json"));
  EXPECT_NE(metrics.find("\"non_finite_records\": 0"), std::string::npos);
  EXPECT_NE(metrics.find("\"records\": 1201"), std::string::npos);
  // Its hash on seed 1, pinned: a change to anything it computes shows here.
  EXPECT_NE(metrics.find("\"trajectory_hash\": \"f05db7607a9d8cc5\""), std::string::npos);
  // Every record streamed to the files: a header and 1201 rows.
  const std::string csv = read_file(dir.path("run/trajectory.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1202);
}

}  // namespace
}  // namespace driftlab
