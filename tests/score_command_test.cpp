// SPDX-License-Identifier: Apache-2.0
// `driftlab score`: a run's own files score as the run did, an estimate in
// another frame scores as its shape once aligned, and bad input is one line.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <tuple>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include "sim/config/json_text.h"
#include "sim/logs/trajectory_file.h"
#include "sim/logs/trajectory_score.h"
#include "test_support.h"

namespace driftlab {
namespace {

using testing::CommandResult;
using testing::run_driftlab;
using testing::source_path;
using testing::TempDir;

// A TUM line of a planar pose.
std::string tum_line(double t, double x, double y, double yaw) {
  char line[160];
  std::snprintf(line, sizeof line, "%.9f %.12f %.12f 0 0 0 %.15f %.15f\n", t, x, y, std::sin(yaw / 2.0), std::cos(yaw / 2.0));
  return line;
}

// A path of 200 poses at 10 Hz, and the same in another frame (rotated by
// `angle`, shifted by (dx, dy), scaled by `scale`).
std::string path_text(double angle = 0.0, double dx = 0.0, double dy = 0.0, double scale = 1.0) {
  std::string text = "# t x y z qx qy qz qw\n";
  for (int i = 0; i < 200; ++i) {
    const double t = 0.1 * i, x = 0.05 * i, y = std::sin(0.05 * i), yaw = std::atan2(0.05 * std::cos(0.05 * i), 0.05);
    const double c = std::cos(angle), s = std::sin(angle);
    text += tum_line(t, scale * (c * x - s * y) + dx, scale * (s * x + c * y) + dy, yaw + angle);
  }
  return text;
}

// A quickstart run made with `run_flags`, and what `driftlab --json score
// WHAT` says of its outputs (`what` given the run's folder): the summary and
// the run's metrics.json, each estimate of the one beside the other's.
struct ScoredRun {
  JsonValue score, run;
};
ScoredRun score_a_run(const TempDir& dir, const std::string& run_flags, const std::string& what) {
  ScoredRun out;
  const CommandResult ran = run_driftlab("-q run " + source_path("scenarios/quickstart.yaml") + " --out " + dir.path("run") + run_flags);
  EXPECT_EQ(ran.exit_code, 0) << ran.out;
  const CommandResult scored = run_driftlab("--json score " + what);
  EXPECT_EQ(scored.exit_code, 0) << scored.out;
  out.score = JsonValue::parse(scored.out);
  out.run = read_json_file(dir.path("run/metrics.json"));
  EXPECT_EQ(out.score["scores"].size(), out.run["estimators"].size());
  return out;
}

// The run's metrics.json and what score says of the run's own files: the
// same numbers, to the precision the files keep (9 decimals of a metre, 10
// significant digits of a covariance).
TEST(ScoreCommand, ARunFoldersFilesScoreAsTheRunDid) {
  TempDir dir;
  const auto [score, run] = score_a_run(dir, "", dir.path("run"));
  for (const JsonValue& s : score["scores"]) {
    const JsonValue& expected = run["estimators"][s["name"].get<std::string>()];
    EXPECT_EQ(s["matched"], 1401);
    EXPECT_EQ(s["unmatched"], 0);
    for (const char* metric : {"ate_rmse_m", "final_position_error_m", "max_position_error_m", "final_heading_error_rad",
                               "max_heading_error_rad"}) {
      EXPECT_NEAR(s["metrics"][metric].get<double>(), expected[metric].get<double>(), 2e-9) << s["name"] << " " << metric;
    }
    // APE's RMSE is driftlab's ATE: the same errors, unaligned.
    EXPECT_NEAR(s["ape_translation_m"]["rmse"].get<double>(), s["metrics"]["ate_rmse_m"].get<double>(), 1e-15);
    if (!expected["nees_mean"].is_null()) {
      EXPECT_NEAR(s["metrics"]["nees_mean"].get<double>() / expected["nees_mean"].get<double>(), 1.0, 1e-6) << s["name"];
    }
  }
}

// An estimator in Python, over the pipe protocol: the trajectory it made, as
// the run recorded it, scores as the run scored it.
TEST(ScoreCommand, APythonEstimatorsRecordedTrajectoryScoresAsTheRunDid) {
  TempDir dir;
  const CommandResult made =
      run_driftlab("-q run " + source_path("examples/python_ekf/corridor_python_ekf.yaml") + " --out " + dir.path("run"));
  ASSERT_EQ(made.exit_code, 0) << made.out;
  const CommandResult scored = run_driftlab("--json score " + dir.path("run/truth.tum") + " " + dir.path("run/ekf.tum"));
  ASSERT_EQ(scored.exit_code, 0) << scored.out;
  const JsonValue score = JsonValue::parse(scored.out);
  const JsonValue ran = read_json_file(dir.path("run/metrics.json"))["estimators"]["ekf"];
  ASSERT_EQ(score["scores"].size(), 1u);
  const JsonValue& s = score["scores"][0];
  EXPECT_EQ(s["name"], "ekf");
  for (const char* metric : {"ate_rmse_m", "final_position_error_m", "max_position_error_m", "final_heading_error_rad"}) {
    EXPECT_NEAR(s["metrics"][metric].get<double>(), ran[metric].get<double>(), 2e-9) << metric;
  }
  EXPECT_NEAR(s["metrics"]["nees_mean"].get<double>() / ran["nees_mean"].get<double>(), 1.0, 1e-6);
}

// A clock 0.137 s behind, found from the trajectories and reported with its
// interval; the poses are then matched at the offset found.
TEST(ScoreCommand, AnEstimatedOffsetIsReportedWithItsInterval) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  std::string late;
  // The path's pose at t + 0.137 stamped t (its heading along the path): an estimate on a clock behind.
  for (int i = 0; i < 180; ++i) {
    const double u = i + 1.37, x = 0.05 * u, y = std::sin(0.05 * u), yaw = std::atan2(0.05 * std::cos(0.05 * u), 0.05);
    late += tum_line(0.1 * i, x, y, yaw);
  }
  const std::string file = dir.write("late.tum", late);
  const CommandResult r = run_driftlab("--json score " + truth + " " + file + " --estimate-offset 0.5 --interpolate");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const JsonValue s = JsonValue::parse(r.out)["scores"][0];
  EXPECT_NEAR(s["offset_s"].get<double>(), 0.137, 2e-3);
  const JsonValue& interval = s["offset_estimated"]["interval_95_s"];
  EXPECT_LE(interval[0].get<double>(), s["offset_s"].get<double>());
  EXPECT_GE(interval[1].get<double>(), s["offset_s"].get<double>());
  EXPECT_EQ(s["matched"], 180);
  EXPECT_LT(s["ape_translation_m"]["max"].get<double>(), 5e-3);
  const CommandResult both = run_driftlab("score " + truth + " " + file + " --estimate-offset 0.5 --offset 0.1");
  EXPECT_EQ(both.exit_code, 2) << both.out;
  EXPECT_NE(both.out.find("--offset gives the offset and --estimate-offset estimates it: give one"), std::string::npos) << both.out;
}

TEST(ScoreCommand, AnEstimateInAnotherFrameScoresAsItsShapeOnceAligned) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  const std::string moved = dir.write("moved.tum", path_text(0.7, 3.0, -2.0));
  const std::string scaled = dir.write("scaled.tum", path_text(-1.2, 1.0, 4.0, 2.5));
  const auto json = [&](const std::string& arguments) {
    const CommandResult r = run_driftlab("--json score " + truth + " " + arguments);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return JsonValue::parse(r.out);
  };
  const JsonValue none = json(moved);
  EXPECT_GT(none["scores"][0]["ape_translation_m"]["rmse"].get<double>(), 1.0);
  const JsonValue se2 = json(moved + " --align se2");
  EXPECT_LT(se2["scores"][0]["ape_translation_m"]["max"].get<double>(), 1e-8);
  EXPECT_NEAR(se2["scores"][0]["alignment"]["rotation_rad"].get<double>(), -0.7, 1e-9);
  // RPE does not depend on the frame: the same before and after alignment.
  EXPECT_NEAR(none["scores"][0]["rpe_translation_m"]["rmse"].get<double>(),
              se2["scores"][0]["rpe_translation_m"]["rmse"].get<double>(), 1e-9);
  const JsonValue sim2 = json(scaled + " --align sim2");
  EXPECT_NEAR(sim2["scores"][0]["alignment"]["scale"].get<double>(), 1.0 / 2.5, 1e-9);
  EXPECT_LT(sim2["scores"][0]["ape_translation_m"]["max"].get<double>(), 1e-8);
  const JsonValue origin = json(moved + " --align origin");
  EXPECT_LT(origin["scores"][0]["ape_translation_m"]["max"].get<double>(), 1e-8);
}

TEST(ScoreCommand, StampsMatchWithinTheBoundAndAnOffsetShiftsThem) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  // The estimate's clock runs 0.25 s late: nothing within 0.01 s, everything with --offset -0.25.
  std::string late;
  for (int i = 0; i < 100; ++i) late += tum_line(0.1 * i + 0.25, 0.05 * i, std::sin(0.05 * i), 0.0);
  const std::string file = dir.write("late.tum", late);
  const CommandResult refused = run_driftlab("score " + truth + " " + file);
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.out.find(file + ": 0 of its 100 poses match a true one (stamps within 0.01 s); it spans 0.25 to 10.15 s"),
            std::string::npos) << refused.out;
  const CommandResult shifted = run_driftlab("--json score " + truth + " " + file + " --offset -0.25");
  ASSERT_EQ(shifted.exit_code, 0) << shifted.out;
  EXPECT_EQ(JsonValue::parse(shifted.out)["scores"][0]["matched"], 100);
  // Interpolated, the truth at 0.25 s past each of its stamps: every pose matches.
  const CommandResult interpolated = run_driftlab("--json score " + truth + " " + file + " --interpolate");
  ASSERT_EQ(interpolated.exit_code, 0) << interpolated.out;
  EXPECT_EQ(JsonValue::parse(interpolated.out)["scores"][0]["matched"], 100);
}

TEST(ScoreCommand, BoundsAreGatesAndANanNeverPasses) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  const std::string estimate = dir.write("moved.tum", path_text(0.0, 0.1, 0.0));
  const std::string held = dir.write("held.yaml", "expect:\n  moved: {ape_translation_rmse_m: {max: 0.11}, rpe_translation_max_m: {max: 1e-6}}\n");
  CommandResult r = run_driftlab("score " + truth + " " + estimate + " --expect " + held);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("bounds: 2 of 2 held"), std::string::npos) << r.out;
  // 0.1 m off, against 0.05: missed, exit 1; no covariance, so no NEES: missed too.
  const std::string missed = dir.write("missed.yaml", "expect:\n  moved: {ape_translation_rmse_m: {max: 0.05}, nees_mean: {max: 6}}\n");
  r = run_driftlab("score " + truth + " " + estimate + " --expect " + missed);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("bounds: 0 of 2 held"), std::string::npos) << r.out;
  // JUnit: a testcase an estimate, a failure a missed bound.
  r = run_driftlab("score " + truth + " " + estimate + " --expect " + missed + " --junit " + dir.path("score.xml"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const std::string junit = testing::read_file(dir.path("score.xml"));
  EXPECT_NE(junit.find("<testsuites name=\"driftlab score\" tests=\"3\" failures=\"2\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("<failure message=\"MISSED: moved.ape_translation_rmse_m = 0.1, expected &lt;= 0.05"), std::string::npos) << junit;
  // Convergence is a localizer's: bounded only with --localizes.
  const std::string converged = dir.write("converged.yaml", "expect:\n  moved: {converged: {min: 1}}\n");
  r = run_driftlab("score " + truth + " " + estimate + " --expect " + converged);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(converged + ":2:22: expect.moved.converged applies to localizing estimates only: give --localizes"),
            std::string::npos) << r.out;
  r = run_driftlab("score " + truth + " " + estimate + " --expect " + converged + " --localizes");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("converged at 0.000 s (within 0.3 m and 10 deg from then on)"), std::string::npos) << r.out;
  const std::string unknown = dir.write("unknown.yaml", "expect:\n  moved: {ape_rmse: {max: 0.05}}\n");
  r = run_driftlab("score " + truth + " " + estimate + " --expect " + unknown);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(unknown + ":2:21: expect.moved.ape_rmse is not a metric of a score"), std::string::npos) << r.out;
}

// Each bad file is one line naming the file, the line and what is wrong; exit 2.
TEST(ScoreCommand, BadTrajectoriesAreOneLineEach) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  struct Case {
    const char* name;
    std::string text, words;
  };
  const std::vector<Case> cases = {
      {"back.tum", tum_line(0.0, 0, 0, 0) + tum_line(0.2, 0, 0, 0) + tum_line(0.1, 0, 0, 0), "back.tum:3: stamp 0.1 goes back from the one before (0.2 s): stamps must increase"},
      {"twice.tum", tum_line(0.0, 0, 0, 0) + tum_line(0.1, 0, 0, 0) + tum_line(0.1, 1, 0, 0), "twice.tum:3: stamp 0.1 repeats the one before (0.1 s)"},
      {"nan.tum", tum_line(0.0, 0, 0, 0) + "0.1 nan 0 0 0 0 0 1\n", "nan.tum:2:5: x_m must be a finite number, got 'nan'"},
      {"quaternion.tum", tum_line(0.0, 0, 0, 0) + "0.1 0 0 0 0 0 0 0\n", "quaternion.tum:2: qx qy qz qw must be a unit quaternion"},
      {"one.tum", tum_line(0.0, 0, 0, 0), "one.tum: holds 1 pose: a trajectory needs two at least"},
      {"header.csv", "time,east,north\n0,0,0\n", "header.csv:1: a CSV trajectory needs a header naming t (first), x, y and yaw"},
  };
  for (const Case& c : cases) {
    const std::string file = dir.write(c.name, c.text);
    const CommandResult r = run_driftlab("score " + truth + " " + file);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << c.name << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.name << ": one line: " << r.out;
  }
  // A covariance that is not one: that sample is degenerate (NEES inf, outside
  // the ellipse), the others scored, and said so; a bound on the count fails it.
  const std::string estimate = dir.write("est.tum", path_text());
  std::string cov = "# t xx xy xt yy yt tt\n";
  for (int i = 0; i < 200; ++i) cov += std::to_string(0.1 * i).substr(0, 8) + (i == 5 ? " -1 0 0 1 0 1\n" : " 1e-4 0 0 1e-4 0 1e-4\n");
  dir.write("est.cov", cov);
  const CommandResult r = run_driftlab("score " + truth + " " + estimate);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("the covariance at 0.5 s (" + dir.path("est.cov") + ") is not positive semi-definite (smallest eigenvalue -1): scored as degenerate (NEES inf)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(", NEES inf, in95 100%, 1 sample(s) with a degenerate covariance (NEES inf)"), std::string::npos)
      << "199 of 200 inside: " << r.out;
  const std::string none = dir.write("none.yaml", "expect:\n  est: {degenerate_covariance_samples: {max: 0}}\n");
  const CommandResult gated = run_driftlab("score " + truth + " " + estimate + " --expect " + none);
  EXPECT_EQ(gated.exit_code, 1) << gated.out;
}

// A run's bag holds its truth (/truth) and its estimates (/estimate/NAME, as
// nav_msgs/Odometry with their covariances): scored against itself, it gives
// the run's own metrics, to the last bits a double keeps.
TEST(ScoreCommand, ARunsBagScoresAsTheRunDid) {
  TempDir dir;
  const auto [score, run] = score_a_run(dir, " --bag " + dir.path("run.bag"), dir.path("run.bag"));
  for (const JsonValue& s : score["scores"]) {
    const JsonValue& expected = run["estimators"][s["name"].get<std::string>()];
    for (const auto& [metric, value] : expected.items()) {
      if (value.is_null()) {
        EXPECT_TRUE(s["metrics"][metric].is_null()) << s["name"] << " " << metric;
      } else if (value.is_number()) {
        EXPECT_NEAR(s["metrics"][metric].get<double>(), value.get<double>(), 1e-12 * std::max(1.0, std::abs(value.get<double>())))
            << s["name"] << " " << metric;
      }
    }
  }
  // A topic of another type is named with the bag's topics.
  const CommandResult wrong = run_driftlab("score " + dir.path("run.bag") + " --topic /joint_states");
  EXPECT_EQ(wrong.exit_code, 2) << wrong.out;
  EXPECT_NE(wrong.out.find("topic /joint_states is sensor_msgs/JointState; a trajectory comes from nav_msgs/Odometry"),
            std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("/estimate/gaussian (nav_msgs/Odometry)"), std::string::npos) << wrong.out;
}

// geometry_msgs/PoseWithCovarianceStamped, as AMCL publishes its estimate:
// the covariance's x, y and yaw entries are the estimate's.
TEST(ScoreCommand, APoseWithCovarianceTopicBringsItsCovariance) {
  TempDir dir;
  const std::string truth = dir.write("truth.tum", path_text());
  {
    rosbag::Bag bag(dir.path("amcl.bag"), rosbag::bagmode::Write);
    for (int i = 0; i < 200; ++i) {
      geometry_msgs::PoseWithCovarianceStamped m;
      m.header.stamp = ros::Time(100.0 + 0.1 * i);
      m.header.frame_id = "map";
      m.pose.pose.position.x = 0.05 * i + 0.01;
      m.pose.pose.position.y = std::sin(0.05 * i);
      const double yaw = std::atan2(0.05 * std::cos(0.05 * i), 0.05);
      m.pose.pose.orientation.z = std::sin(yaw / 2.0);
      m.pose.pose.orientation.w = std::cos(yaw / 2.0);
      m.pose.covariance[0] = m.pose.covariance[7] = 1e-4;  // x, y: σ = 1 cm
      m.pose.covariance[35] = 1e-6;                       // yaw
      bag.write("/amcl_pose", ros::Time(100.0 + 0.1 * i), m);
    }
  }
  const CommandResult r = run_driftlab("--json score " + truth + " " + dir.path("amcl.bag") + " --topic /amcl_pose --offset -100");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const JsonValue s = JsonValue::parse(r.out)["scores"][0];
  EXPECT_EQ(s["name"], "amcl_pose");
  EXPECT_EQ(s["matched"], 200);
  EXPECT_NEAR(s["ape_translation_m"]["mean"].get<double>(), 0.01, 1e-9);
  // 1 cm off in x against σ = 1 cm: NEES (x term) 1 at every pose, the heading's error ~0.
  EXPECT_NEAR(s["metrics"]["nees_mean"].get<double>(), 1.0, 1e-6);
}

TEST(TrajectoryFile, CsvAndKittiReadAsTheirTumTwin) {
  TempDir dir;
  const TrajectoryFile tum = read_trajectory_file(dir.write("a.tum", tum_line(0.0, 1.0, 2.0, 0.5) + tum_line(0.1, 1.5, 2.0, -0.25)));
  const TrajectoryFile csv = read_trajectory_file(dir.write("a.csv", "t,x,y,yaw\n0,1,2,0.5\n0.1,1.5,2,-0.25\n"));
  const TrajectoryFile kitti = read_trajectory_file(dir.write("a.kitti", [] {
    std::string text;
    for (const auto& [x, y, yaw] : {std::tuple{1.0, 2.0, 0.5}, std::tuple{1.5, 2.0, -0.25}}) {
      char line[256];
      std::snprintf(line, sizeof line, "%.17g %.17g 0 %.17g %.17g %.17g 0 %.17g 0 0 1 0\n", std::cos(yaw), -std::sin(yaw), x,
                    std::sin(yaw), std::cos(yaw), y);
      text += line;
    }
    return text;
  }()));
  ASSERT_EQ(csv.poses.size(), 2u);
  ASSERT_EQ(kitti.poses.size(), 2u);
  EXPECT_FALSE(kitti.stamped);
  for (std::size_t i = 0; i < 2; ++i) {
    for (const TrajectoryFile* f : {&csv, &kitti}) {
      EXPECT_NEAR(f->poses[i].pose.x_m, tum.poses[i].pose.x_m, 1e-12);
      EXPECT_NEAR(f->poses[i].pose.y_m, tum.poses[i].pose.y_m, 1e-12);
      EXPECT_NEAR(f->poses[i].pose.theta_rad, tum.poses[i].pose.theta_rad, 1e-12);
    }
  }
  // KITTI is matched pose by pose, with KITTI only.
  EXPECT_NE(testing::error_of([&] { score_trajectory(tum, kitti, {}); }).find("KITTI files are matched pose by pose"),
            std::string::npos);
  EXPECT_EQ(score_trajectory(kitti, kitti, {}).matched, 2u);
}

}  // namespace
}  // namespace driftlab
