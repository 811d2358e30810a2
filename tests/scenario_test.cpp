// SPDX-License-Identifier: Apache-2.0
// End-to-end: scenarios run headless, score themselves, write run folders,
// stay deterministic, and the command line's exit codes tell CI what happened.
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "sim/session/expectations.h"
#include "sim/logs/log_replay.h"
#include "sim/run/run_log.h"
#include "sim/session/run_folder.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::read_file;
using driftlab::testing::CommandResult;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

std::size_t count_lines(const std::string& text) {
  std::size_t lines = 0;
  for (const char c : text) lines += c == '\n';
  return lines;
}

// Every shipped scenario's trajectory hash at its own seed (1 but for kidnapped_laser), and the hash of the
// replay of its recorded log (the same, bit for bit), as they were before the
// sim/ layers were cut: any change to what a run computes shows here first.
const std::map<std::string, std::string>& shipped_hashes() {
  static const std::map<std::string, std::string> kHashes = {
      {"quickstart", "7d805f2c963b8f41"},    {"corridor_slip", "6989531a50622f45"},
      {"square_tile", "77d1bddc643556b8"},   {"square_carpet", "58ee6d0eb470a81f"},
      {"corridor_long", "42c8e453380a3d2e"}, {"office_goto", "b8b0c6511aea183a"},
      {"corridor_tracking", "52c5ff1fea279400"}, {"office_global", "63317be760f94cf1"},
      {"office_global_kld", "9e30449f236fb1ef"}, {"kidnapped", "4049292b3dda6aee"},
      {"umbmark", "dc59631a75d5eba2"},       {"fit_drive", "febb69ce375d0def"},
      {"office_map_global", "87e980d2a0697161"}, {"office_global_laser", "2308c85ff3cba184"},
      {"corridor_tracking_laser", "5c49126841bc1b16"}, {"kidnapped_laser", "c27173920a401d2a"},
  };
  return kHashes;
}

std::string hex(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, hash);
  return text;
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, PassesItsThresholdsAndReplaysToItsRecordedHash) {
  const Scenario scenario = load_scenario(source_path("scenarios/" + GetParam() + ".yaml"));  // at its own seed
  RunOptions options;
  options.keep_encoder_readings = true;
  const RunResult result = run_scenario(scenario, options);
  ASSERT_FALSE(result.robot_tipped);
  ASSERT_FALSE(scenario.expectations.empty());
  for (const auto& outcome : check_expectations(scenario.expectations, result)) {
    EXPECT_TRUE(outcome.passed) << outcome.describe();
  }
  for (const auto& estimate : result.estimates) {
    std::cout << "[ figure ] " << GetParam() << " " << estimate.name << ": ATE " << estimate.metrics.ate_rmse_m
              << " m, final " << estimate.metrics.final_position_error_m << " m over "
              << estimate.metrics.truth_path_length_m << " m, NEES " << estimate.metrics.nees_mean << "\n";
  }
  EXPECT_NEAR(result.sim_time_s, scenario.duration_s, 1e-9);
  EXPECT_EQ(hex(result.trajectory_hash), shipped_hashes().at(GetParam()));

  // Its recorded log, replayed: the same estimates, so the same hash.
  TempDir dir;
  for (const auto& [name, text] : record_run_log(scenario, result, {}, dir.path())) dir.write(name, text);
  const RunResult replayed = replay_log(load_replay_config(dir.path("replay.yaml")));
  EXPECT_EQ(hex(replayed.trajectory_hash), shipped_hashes().at(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenario,
                         ::testing::Values("quickstart", "corridor_slip", "square_tile", "square_carpet",
                                           "corridor_long", "office_goto", "corridor_tracking", "office_global",
                                           "office_global_kld", "kidnapped", "umbmark", "fit_drive", "office_map_global",
                                           "office_global_laser", "corridor_tracking_laser", "kidnapped_laser"));

TEST(OfficeGoto, ReportsHowFarTheRobotEndedFromEachGoal) {
  const Scenario scenario = load_scenario(source_path("scenarios/office_goto.yaml"));
  const RunResult result = run_scenario(scenario);
  ASSERT_EQ(result.goals.size(), 5u);
  // 1 m in front of door 2 (−2.5, 1, heading 0 along its wall), facing it.
  EXPECT_NEAR(result.goals[0].X_map_goal.x_m, -2.5, 1e-12);
  EXPECT_NEAR(result.goals[0].X_map_goal.y_m, 0.0, 1e-12);
  EXPECT_NEAR(result.goals[0].X_map_goal.theta_rad, M_PI / 2.0, 1e-7);
  double last_reached = 0.0;
  for (const GoalResult& goal : result.goals) {
    EXPECT_TRUE(goal.reached) << goal.artifact;
    EXPECT_GT(goal.reached_at_s, last_reached);
    last_reached = goal.reached_at_s;
    EXPECT_NEAR(goal.position_error_m, goal.X_map_truth.distance_to(goal.X_map_goal), 1e-12);
  }
  EXPECT_LT(result.goals[0].position_error_m, 0.1);  // 5.5 m of odometry from the start
  const std::string json = metrics_json(scenario, result, check_expectations(scenario.expectations, result));
  EXPECT_NE(json.find("\"artifact\": \"junction_1\""), std::string::npos);
}

TEST(Quickstart, DrivesThreeLapsOfTheSquare) {
  const RunResult result = run_scenario(load_scenario(source_path("scenarios/quickstart.yaml")));
  // Three laps of a 3 m square: 36 m of travel, give or take the drift.
  EXPECT_NEAR(result.estimates[0].metrics.truth_path_length_m, 36.0, 0.5);
}

TEST(Determinism, TheSameSeedGivesBitIdenticalTrajectoriesAndAnotherSeedDoesNot) {
  const Scenario scenario = load_scenario(source_path("scenarios/quickstart.yaml"));
  const RunResult first = run_scenario(scenario);
  const RunResult second = run_scenario(scenario);
  EXPECT_EQ(first.trajectory_hash, second.trajectory_hash);
  ASSERT_EQ(first.truth.size(), second.truth.size());
  for (std::size_t i = 0; i < first.truth.size(); ++i) {
    ASSERT_EQ(first.truth[i].pose.x_m, second.truth[i].pose.x_m) << "sample " << i;
    ASSERT_EQ(first.estimates[0].trajectory[i].pose.theta_rad, second.estimates[0].trajectory[i].pose.theta_rad);
  }
  const RunResult other = run_scenario(load_scenario(source_path("scenarios/quickstart.yaml"), 2));
  EXPECT_NE(first.trajectory_hash, other.trajectory_hash);
}

TEST(CommandLine, RunWritesACompleteRunFolderAndExitsZero) {
  TempDir dir;
  const CommandResult run =
      run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --seed 3 --out " + dir.path("run"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("dead_reckoning"), std::string::npos) << run.out;
  const std::string truth = read_file(dir.path("run/truth.tum"));
  const std::string estimate = read_file(dir.path("run/dead_reckoning.tum"));
  // 140 s at 10 Hz: 1401 samples and a comment line.
  EXPECT_EQ(count_lines(truth), 1402u);
  EXPECT_EQ(count_lines(estimate), 1402u);
  EXPECT_EQ(truth.substr(truth.find('\n') + 1, 44), "0.000000 0.000000000 0.000000000 0 0 0 0.000");
  const std::string csv = read_file(dir.path("run/trajectory.csv"));
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("t_s,truth_x_m,truth_y_m,truth_theta_rad,dead_reckoning_x_m,dead_reckoning_y_m,"
                         "dead_reckoning_theta_rad,dead_reckoning_arc_x_m,dead_reckoning_arc_y_m,"
                         "dead_reckoning_arc_theta_rad,gaussian_x_m,gaussian_y_m,gaussian_theta_rad,"
                         "gaussian_cov_xx_m2,gaussian_cov_xy_m2,gaussian_cov_xtheta_m_rad,gaussian_cov_yy_m2,"
                         "gaussian_cov_ytheta_m_rad,gaussian_cov_thetatheta_rad2,gaussian_nees,samples_x_m",
                         0),
            0u)
      << header;
  // The covariance the TUM layout cannot hold, beside it.
  const std::string covariance = read_file(dir.path("run/gaussian.cov"));
  EXPECT_EQ(count_lines(covariance), 1402u);
  EXPECT_EQ(covariance.rfind("# t cov_xx_m2 cov_xy_m2 cov_xtheta_m_rad cov_yy_m2 cov_ytheta_m_rad cov_thetatheta_rad2", 0),
            0u);
  EXPECT_FALSE(std::filesystem::exists(dir.path("run/dead_reckoning.cov")));
  const std::string metrics = read_file(dir.path("run/metrics.json"));
  EXPECT_NE(metrics.find("\"seed\": 3,"), std::string::npos);
  EXPECT_NE(metrics.find("\"passed\": true"), std::string::npos);
  EXPECT_NE(metrics.find("\"trajectory_hash\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path("run/scenario.yaml")));
  EXPECT_EQ(read_file(dir.path("run/snapshot_t0140.0.png")).substr(1, 3), "PNG");  // quickstart asks for one at the end
  EXPECT_EQ(read_file(dir.path("run/map.csv")).rfind("x1_m,y1_m,x2_m,y2_m\n", 0), 0u);
}

TEST(CommandLine, AMissedThresholdExitsOneAndSaysWhich) {
  TempDir dir;
  std::string scenario = read_file(source_path("scenarios/quickstart.yaml"));
  const std::string bound = "final_position_error_m: {max: 0.50}";
  scenario.replace(scenario.find(bound), bound.size(), "final_position_error_m: {max: 0.0001}");
  // Paths in a scenario are relative to its own folder: point the copy at the sources.
  scenario.replace(scenario.find("../worlds/"), 10, source_path("worlds") + "/");
  scenario.replace(scenario.find("../robots/"), 10, source_path("robots") + "/");
  const std::string copy = dir.write("impossible.yaml", scenario);
  const CommandResult run = run_driftlab("run " + copy + " --out " + dir.path("run"));
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.out.find("FAILED dead_reckoning.final_position_error_m"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("expected <= 0.0001"), std::string::npos) << run.out;
  EXPECT_NE(read_file(dir.path("run/metrics.json")).find("\"passed\": false"), std::string::npos);
}

TEST(CommandLine, BadInputExitsTwoWithOneLineAndWritesNothing) {
  TempDir dir;
  const std::string bad = dir.write("bad.yaml", "name: bad\nduration_s: -1\n");
  const CommandResult run = run_driftlab("run " + bad + " --out " + dir.path("run"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(count_lines(run.out), 1u) << run.out;
  EXPECT_EQ(run.out.rfind(bad + ":", 0), 0u) << run.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path("run")));

  EXPECT_EQ(run_driftlab("run").exit_code, 2);
  EXPECT_EQ(run_driftlab("fly " + bad).exit_code, 2);
  EXPECT_EQ(run_driftlab("run " + dir.path("missing.yaml")).exit_code, 2);
}

TEST(CommandLine, ReplacesAnEarlierRunFolderEvenWhenNamedWithATrailingSlash) {
  TempDir dir;
  const std::string scenario = source_path("scenarios/corridor_slip.yaml");
  ASSERT_EQ(run_driftlab("run " + scenario + " --out " + dir.path("run")).exit_code, 0);
  const CommandResult again = run_driftlab("run " + scenario + " --seed 2 --out " + dir.path("run") + "/");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(read_file(dir.path("run/metrics.json")).find("\"seed\": 2,"), std::string::npos);
}

TEST(CommandLine, RenderWritesOneSnapshotAndPlotWritesThreePlots) {
  TempDir dir;
  const std::string scenario = source_path("scenarios/office_goto.yaml");
  const CommandResult render =
      run_driftlab("render " + scenario + " --at 12 --size 320x200 --view robot --out " + dir.path("at12.png"));
  ASSERT_EQ(render.exit_code, 0) << render.out;
  const std::string png = read_file(dir.path("at12.png"));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Width and height, big-endian, in the IHDR chunk.
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 320u);
  EXPECT_EQ(be32(20), 200u);
  EXPECT_EQ(run_driftlab("render " + scenario + " --at 1000").exit_code, 2);
  EXPECT_EQ(run_driftlab("render " + scenario + " --at 1 --size 10x10000").exit_code, 2);

  ASSERT_EQ(run_driftlab("run " + source_path("scenarios/square_tile.yaml") + " --out " + dir.path("run")).exit_code, 0);
  const CommandResult plot = run_driftlab("plot " + dir.path("run"));
  ASSERT_EQ(plot.exit_code, 0) << plot.out;
  for (const char* name : {"errors.png", "nees.png", "trajectories.png"}) {
    EXPECT_EQ(read_file(dir.path(std::string("run/") + name)).substr(1, 3), "PNG") << name;
  }
}

TEST(CommandLine, RefusesToReplaceAFolderThatIsNotARunFolder) {
  TempDir dir;
  dir.write("precious/notes.txt", "keep me");
  const CommandResult run =
      run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --out " + dir.path("precious"));
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_EQ(read_file(dir.path("precious/notes.txt")), "keep me");
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace driftlab

namespace driftlab {
namespace {

TEST(CorridorSlip, TheWaxedPatchMakesDeadReckoningMisjudgeTheRange) {
  Scenario scenario = load_scenario(source_path("scenarios/corridor_slip.yaml"));
  const RunResult with_wax = run_scenario(scenario);
  for (const auto& outcome : check_expectations(scenario.expectations, with_wax)) {
    EXPECT_TRUE(outcome.passed) << outcome.describe();
  }
  // The same run with the patch as grippy as tile: the slip, and the error, go.
  scenario.world.surfaces[scenario.world.find_surface("waxed_tile")].friction = 0.9;
  const RunResult without_wax = run_scenario(scenario);
  const double rpe_wax = with_wax.estimates[0].metrics.rpe_trans_m_per_m;
  const double rpe_tile = without_wax.estimates[0].metrics.rpe_trans_m_per_m;
  std::cout << "[ figure ] corridor RPE: waxed patch " << rpe_wax << " m/m, patch as tile " << rpe_tile << " m/m\n";
  EXPECT_LT(rpe_tile, 0.005);
  EXPECT_GT(rpe_wax, 5.0 * rpe_tile);
}

}  // namespace
}  // namespace driftlab
