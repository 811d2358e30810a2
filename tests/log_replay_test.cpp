// SPDX-License-Identifier: Apache-2.0
// Logs of real robots: their readers' rules for messy stamps, ground truth
// interpolation, and replay, which must give a simulated run's estimates bit
// for bit from its recorded log.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sim/config/config_error.h"
#include "sim/logs/log_replay.h"
#include "sim/logs/odometry_log.h"
#include "sim/logs/truth_log.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::error_of;
using driftlab::testing::TempDir;

TEST(OdometryLog, TicksDropRepeatsAndLateStampsAndReportGaps) {
  TempDir dir;
  const std::string file = dir.write("ticks.csv",
                                     "t_s,left,right\n"  // a header
                                     "0.0, 0, 0\n"
                                     "0.1, 10, 12   # comment\n"
                                     "0.1, 10, 12\n"  // repeated line
                                     "0.05, 4, 5\n"   // late stamp
                                     "0.2 20 24\n"
                                     "\n"
                                     "3.5 30 36\n");  // a gap of 3.3 s
  const OdometryLog log = read_odometry_log(file, {OdometryLogFormat::kTicks, 1.0});
  EXPECT_EQ(log.lines, 6u);
  EXPECT_EQ(log.repeats_dropped, 1u);
  EXPECT_EQ(log.out_of_order, 1u);
  EXPECT_EQ(log.gaps, 1u);
  ASSERT_EQ(log.ticks.size(), 4u);
  EXPECT_EQ(log.ticks[3].left_ticks, 30);
  EXPECT_EQ(log.first_t_s, 0.0);
  EXPECT_EQ(log.last_t_s, 3.5);
  ASSERT_EQ(log.events.size(), 2u);
  EXPECT_EQ(log.events[0].what, "gap of 3.300 s after 0.200 s: the counts across it taken as one step");
  EXPECT_EQ(log.events[1].what, "1 repeated lines dropped, 1 out-of-order stamps dropped");
}

TEST(OdometryLog, IncrementsAreSortedBackAndTheFirstLineOnlyStarts) {
  TempDir dir;
  const std::string file = dir.write("inc.txt", "0 9 9\n0.2 0.1 0.0\n0.1 0.2 0.01\n0.3 0.3 -0.02\n");
  const OdometryLog log = read_odometry_log(file, {OdometryLogFormat::kIncrements, 1.0});
  EXPECT_EQ(log.out_of_order, 1u);
  ASSERT_EQ(log.increments.size(), 4u);
  EXPECT_EQ(log.increments[0].increment.delta_s_m, 0.0);  // motion before the start
  EXPECT_EQ(log.increments[1].t_s, 0.1);
  EXPECT_EQ(log.increments[1].increment.delta_s_m, 0.2);
  EXPECT_EQ(log.increments[2].increment.delta_s_m, 0.1);
  EXPECT_EQ(log.increments[3].increment.delta_theta_rad, -0.02);
}

TEST(OdometryLog, VelocitiesIntegrateByTheTrapezoidAndNotAcrossAGap) {
  TempDir dir;
  const std::string file = dir.write("vel.txt", "0 0 0\n1 1 0.5\n2 1 0.5\n2 2 0.5\n4.5 2 0.5\n5 2 0\n");
  const OdometryLog log = read_odometry_log(file, {OdometryLogFormat::kVelocities, 1.0});
  ASSERT_EQ(log.increments.size(), 6u);
  EXPECT_EQ(log.increments[0].increment.delta_s_m, 0.0);
  EXPECT_DOUBLE_EQ(log.increments[1].increment.delta_s_m, 0.5);       // (0 + 1)/2 · 1 s
  EXPECT_DOUBLE_EQ(log.increments[1].increment.delta_theta_rad, 0.25);
  EXPECT_DOUBLE_EQ(log.increments[2].increment.delta_s_m, 1.0);
  EXPECT_EQ(log.increments[3].increment.delta_s_m, 0.0);  // a repeated stamp with a new speed
  EXPECT_EQ(log.increments[4].increment.delta_s_m, 0.0);  // 2.5 s gap: not integrated
  EXPECT_DOUBLE_EQ(log.increments[5].increment.delta_s_m, 1.0);
  EXPECT_DOUBLE_EQ(log.increments[5].increment.delta_theta_rad, 0.125);
  ASSERT_EQ(log.gaps, 1u);
  EXPECT_EQ(log.events[0].what, "gap of 2.500 s after 2.000 s: not integrated (5.000 m and 1.2500 rad at the speeds either side)");
}

// A 0.5 s hole in a 10 Hz velocity log (five median steps): bridged by the
// trapezoid of the speeds either side, with the mean square error the same
// bridge makes over every gap-free stretch of at least 0.5 s around it (the
// whole log lies within 10 s of it here), each widened until ±1.96σ holds
// 95% of the errors; computed here stretch by stretch.
std::string velocity_log(TempDir& dir, const std::string& name, const std::vector<std::array<double, 3>>& lines) {
  std::string text;
  char line[96];
  for (const auto& [t, v, w] : lines) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", t, v, w);
    text += line;
  }
  return dir.write(name, text);
}

TEST(OdometryLog, AGapInVelocitiesIsBridgedWithTheVarianceOfTheSameBridgeAroundIt) {
  TempDir dir;
  std::vector<std::array<double, 3>> lines;
  for (int k = 0; k <= 10; ++k) lines.push_back({0.1 * k, 0.2 + 0.01 * (k % 3), 0.1 - 0.02 * (k % 2)});
  for (int k = 15; k <= 30; ++k) lines.push_back({0.1 * k, 0.3 - 0.01 * (k % 2), 0.05 + 0.01 * (k % 3)});
  const OdometryLog log = read_odometry_log(velocity_log(dir, "vel.txt", lines), {OdometryLogFormat::kVelocities, 1.0});
  ASSERT_EQ(log.bridged.size(), 1u);
  EXPECT_EQ(log.bridged[0], 11u);
  EXPECT_TRUE(log.unintegrated.empty());
  EXPECT_NEAR(log.gap_threshold_s, 0.3, 1e-12);  // three median steps
  const double T = lines[11][0] - lines[10][0];
  EXPECT_NEAR(log.bridged_s, T, 1e-15);
  double ss = 0.0, tt = 0.0, st = 0.0;
  int stretches = 0;
  std::vector<double> sizes_s, sizes_t;
  for (std::size_t a = 0; a < lines.size(); ++a) {
    std::size_t b = a + 1;
    while (b < lines.size() && lines[b][0] < lines[a][0] + T) ++b;
    if (b == lines.size() || (a < 11 && b >= 11)) continue;  // past the end, or across the gap
    double s = 0.0, theta = 0.0;
    for (std::size_t j = a + 1; j <= b; ++j) {
      s += 0.5 * (lines[j - 1][1] + lines[j][1]) * (lines[j][0] - lines[j - 1][0]);
      theta += 0.5 * (lines[j - 1][2] + lines[j][2]) * (lines[j][0] - lines[j - 1][0]);
    }
    const double e_s = s - 0.5 * (lines[a][1] + lines[b][1]) * (lines[b][0] - lines[a][0]);
    const double e_t = theta - 0.5 * (lines[a][2] + lines[b][2]) * (lines[b][0] - lines[a][0]);
    ss += e_s * e_s, tt += e_t * e_t, st += e_s * e_t;
    sizes_s.push_back(std::abs(e_s));
    sizes_t.push_back(std::abs(e_t));
    ++stretches;
  }
  // The 95th percentile of 17 sizes is the 17th smallest (⌈0.95·17⌉ = 17): the largest.
  const double wide_s = std::pow(*std::max_element(sizes_s.begin(), sizes_s.end()) / 1.959963984540054, 2);
  const double wide_t = std::pow(*std::max_element(sizes_t.begin(), sizes_t.end()) / 1.959963984540054, 2);
  const double scale_s = std::max(1.0, wide_s / (ss / stretches)), scale_t = std::max(1.0, wide_t / (tt / stretches));
  EXPECT_EQ(stretches, 17);  // 6 before the gap, 11 after
  const TimedIncrement& step = log.increments[11];
  EXPECT_DOUBLE_EQ(step.increment.delta_s_m, 0.5 * (lines[10][1] + lines[11][1]) * T);
  EXPECT_DOUBLE_EQ(step.increment.delta_theta_rad, 0.5 * (lines[10][2] + lines[11][2]) * T);
  EXPECT_GT(scale_s, 1.0);  // this log's errors are not normal: its largest is over 1.96 root mean squares
  EXPECT_NEAR(step.increment.added.s_m2, scale_s * ss / stretches, 1e-12 * scale_s * ss / stretches);
  EXPECT_NEAR(step.increment.added.theta_rad2, scale_t * tt / stretches, 1e-12 * scale_t * tt / stretches);
  EXPECT_NEAR(step.increment.added.s_theta_m_rad, std::sqrt(scale_s * scale_t) * st / stretches,
              1e-12 * std::sqrt(scale_s * scale_t * ss * tt) / stretches);
  EXPECT_GT(step.increment.added.s_m2, 0.0);
  EXPECT_EQ(log.bridged_variance.s_m2, step.increment.added.s_m2);
  for (std::size_t i = 0; i < log.increments.size(); ++i) {
    if (i != 11) {
      EXPECT_TRUE(log.increments[i].increment.added.is_zero()) << i;
    }
  }
  ASSERT_EQ(log.events.size(), 2u);
  EXPECT_EQ(log.events[0].what.rfind("gap of 0.500 s after 1.000 s: bridged at the speeds either side (0.125 m and 0.0375 rad, σ ", 0), 0u)
      << log.events[0].what;
  EXPECT_NE(log.events[0].what.find(", from 17 stretches around it)"), std::string::npos) << log.events[0].what;
  EXPECT_EQ(log.events[1].what.rfind("1 gaps (steps over 0.300 s) bridged, 0.500 s in all, adding variance ", 0), 0u)
      << log.events[1].what;
  // A gap longer than max_gap_s is a break, not bridged.
  const OdometryLog broken = read_odometry_log(dir.path("vel.txt"), {OdometryLogFormat::kVelocities, 0.4});
  EXPECT_TRUE(broken.bridged.empty());
  ASSERT_EQ(broken.unintegrated.size(), 1u);
  EXPECT_EQ(broken.increments[11].increment.delta_s_m, 0.0);
  // So is one with fewer than ten stretches to size it: here the log after it cut to 0.7 s.
  lines.resize(19);
  const OdometryLog short_log = read_odometry_log(velocity_log(dir, "short.txt", lines), {OdometryLogFormat::kVelocities, 1.0});
  EXPECT_TRUE(short_log.bridged.empty());
  ASSERT_EQ(short_log.unintegrated.size(), 1u);
  EXPECT_NE(short_log.events[0].what.find("too few stretches of its length measured around it to bridge it"), std::string::npos)
      << short_log.events[0].what;
}

// Speeds whose changes are alike everywhere, so that the stretches around a
// gap err as its bridge does: speeds that wander as correlated Brownian
// motions (diffusions 0.02 m²/s³ and 0.05 rad²/s³, correlation 0.6),
// integrated on a 1 ms grid, logged at 50 Hz with 0.6 s missing. Their
// errors are normal, so the widening to a 95% interval barely acts. Over
// 1500 logs the bridged increment's error, standardized by its 2×2
// covariance, has a mean square of 2 (χ² of 2 degrees of freedom): its
// standard error there is √(4/1500) = 0.052, and a covariance taken from
// some 340 overlapping stretches, widened where their 95th percentile
// happens to lie high, moves the mean by a few percent; ±0.25 is 4.8
// standard errors (p < 2e-6).
TEST(OdometryLog, ABridgedGapsVarianceHoldsForSpeedsThatWanderAsItAssumes) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  const double q_v = 0.02, q_w = 0.05, rho = 0.6, fine = 0.001;
  const int per_record = 20, before = 200, gap = 30, after = 200;  // 50 Hz; 4 s, 0.6 s, 4 s
  double sum = 0.0;
  const int logs = 1500;
  for (int n = 0; n < logs; ++n) {
    std::vector<LogRecord> records;
    double v = 0.3, w = 0.0, s_in_gap = 0.0, theta_in_gap = 0.0;
    const int steps = (before + gap + after) * per_record;
    for (int k = 0; k <= steps; ++k) {
      if (k % per_record == 0) {
        const int record = k / per_record;
        if (record <= before || record >= before + gap) {
          records.push_back({static_cast<int>(records.size()) + 1, {k * fine, v, w}});
        }
      }
      const double z1 = normal(random), z2 = rho * z1 + std::sqrt(1.0 - rho * rho) * normal(random);
      const double v_next = v + std::sqrt(q_v * fine) * z1, w_next = w + std::sqrt(q_w * fine) * z2;
      if (k >= before * per_record && k < (before + gap) * per_record) {
        s_in_gap += 0.5 * (v + v_next) * fine;
        theta_in_gap += 0.5 * (w + w_next) * fine;
      }
      v = v_next, w = w_next;
    }
    const OdometryLog log = odometry_log_from_records(records, {OdometryLogFormat::kVelocities, 1.0}, {"brownian", ""});
    ASSERT_EQ(log.bridged.size(), 1u);
    const OdometryIncrement& bridged = log.increments[log.bridged[0]].increment;
    Eigen::Matrix2d C;
    C << bridged.added.s_m2, bridged.added.s_theta_m_rad, bridged.added.s_theta_m_rad, bridged.added.theta_rad2;
    const Eigen::Vector2d e(s_in_gap - bridged.delta_s_m, theta_in_gap - bridged.delta_theta_rad);
    sum += e.dot(C.inverse() * e);
  }
  const double mean_square = sum / logs;
  std::printf("[ figure ] bridged gaps of Brownian speeds: standardized mean square %.3f (2 when right)\n", mean_square);
  EXPECT_NEAR(mean_square, 2.0, 0.25);
}

TEST(OdometryLog, AMalformedLineNamesItsFileLineAndColumn) {
  TempDir dir;
  const std::string bad = dir.write("bad.txt", "0 0 0\n0.1 0.2 nan\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(bad, {OdometryLogFormat::kIncrements, 1.0}); }),
            bad + ":2:9: delta_theta_rad must be a finite number, got 'nan'");
  const std::string short_line = dir.write("short.txt", "0 0 0\n0.1 0.2\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(short_line, {OdometryLogFormat::kVelocities, 1.0}); }),
            short_line + ":2:1: expected 3 fields (t_s v_m_s omega_rad_s), got 2");
  const std::string fractional = dir.write("frac.txt", "0 0 0\n0.1 2.5 3\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(fractional, {OdometryLogFormat::kTicks, 1.0}); }),
            fractional + ":2: left_ticks must be a whole number of ticks");
  const std::string one = dir.write("one.txt", "0 0 0\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(one, {OdometryLogFormat::kTicks, 1.0}); }),
            one + ": needs at least two usable lines of odometry");
  EXPECT_EQ(error_of([&] { read_odometry_log(dir.path("none.txt"), {OdometryLogFormat::kTicks, 1.0}); }),
            dir.path("none.txt") + ": cannot open file: No such file or directory");
}

TEST(TruthLog, TumHeadingIsTheQuaternionsYawAndInterpolationStaysOnTheCircle) {
  TempDir dir;
  // Yaw 170° then −170°: the way between crosses ±180°, not 0°.
  const double a = 170.0 * M_PI / 180.0, b = -170.0 * M_PI / 180.0;
  char text[256];
  std::snprintf(text, sizeof text, "# tum\n1.0 0 0 0 0 0 %.17g %.17g\n2.0 1 2 0 0 0 %.17g %.17g\n4.0 1 2 0 0 0 0 1\n",
                std::sin(a / 2), std::cos(a / 2), std::sin(b / 2), std::cos(b / 2));
  const TruthLog log = read_truth_log(dir.write("truth.tum", text), TruthLogFormat::kTum);
  ASSERT_EQ(log.poses.size(), 3u);
  EXPECT_NEAR(log.poses[0].pose.theta_rad, a, 1e-12);
  Pose2 p;
  ASSERT_TRUE(interpolate_truth(log.poses, 1.5, 1.0, &p));
  EXPECT_DOUBLE_EQ(p.x_m, 0.5);
  EXPECT_DOUBLE_EQ(p.y_m, 1.0);
  EXPECT_NEAR(std::abs(p.theta_rad), M_PI, 1e-12);
  ASSERT_TRUE(interpolate_truth(log.poses, 2.0, 1.0, &p));
  EXPECT_EQ(p.x_m, 1.0);                        // a logged stamp: its pose exactly
  EXPECT_FALSE(interpolate_truth(log.poses, 0.99, 1.0, &p));  // never extrapolated
  EXPECT_FALSE(interpolate_truth(log.poses, 4.01, 1.0, &p));
  EXPECT_FALSE(interpolate_truth(log.poses, 3.0, 1.0, &p));   // inside a 2 s gap
  EXPECT_TRUE(interpolate_truth(log.poses, 3.0, 2.5, &p));
}

TEST(TruthLog, RepeatedAndLateStampsAreDroppedAndCounted) {
  TempDir dir;
  const TruthLog log = read_truth_log(dir.write("t.txt", "0 0 0 0\n1 1 0 0\n1 5 5 0\n0.5 9 9 0\n2 2 0 0\n"),
                                      TruthLogFormat::kPlain);
  EXPECT_EQ(log.poses.size(), 3u);
  EXPECT_EQ(log.dropped, 2u);
  EXPECT_EQ(log.poses[1].pose.x_m, 1.0);
}

TEST(Replay, ARecordedRunReplaysToTheSameEstimatesAndHash) {
  TempDir dir;
  // Localization with sonars, and the odometry estimators, cut to 12 s.
  for (const std::string scenario : {"corridor_tracking", "quickstart"}) {
    const std::string run_dir = dir.path(scenario + "-run"), replay_dir = dir.path(scenario + "-replay");
    const CommandResult run = run_driftlab("run " + source_path("scenarios/" + scenario + ".yaml") +
                                           " --set duration_s=12 --record --out " + run_dir);
    ASSERT_NE(run.out.find("log: "), std::string::npos) << run.out;
    const CommandResult replay = run_driftlab("replay " + run_dir + "/replay.yaml --out " + replay_dir);
    ASSERT_NE(replay.out.find("driftlab replay: "), std::string::npos) << replay.out;
    const std::string hash = run.out.substr(run.out.find("hash "), 21);
    EXPECT_NE(replay.out.find(hash), std::string::npos) << run.out << replay.out;
    EXPECT_EQ(read_file(run_dir + "/trajectory.csv"), read_file(replay_dir + "/trajectory.csv"));
    EXPECT_EQ(replay.exit_code, run.exit_code);
  }
}

TEST(Replay, AReplayWithAWorldDrawsItsSnapshots) {
  TempDir dir;
  const std::string run_dir = dir.path("run");
  ASSERT_EQ(run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --set duration_s=8 --record --out " + run_dir)
                .exit_code,
            0);
  const std::string config = dir.write("run/snap.yaml", read_file(run_dir + "/replay.yaml") + "snapshots: [{at: 4}, {at: end}]\n");
  const CommandResult replay = run_driftlab("replay " + config + " --out " + dir.path("replay"));
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  EXPECT_TRUE(std::filesystem::exists(dir.path("replay/snapshot_t0004.0.png"))) << replay.out;
  EXPECT_TRUE(std::filesystem::exists(dir.path("replay/snapshot_t0008.0.png"))) << replay.out;
  EXPECT_EQ(read_file(dir.path("replay/snapshot_t0008.0.png")).substr(1, 3), "PNG");
}

// A 30 s quickstart run with its log, and each encoder sample's wheel motion
// since the one before, as the estimators compute it.
struct RecordedMotion {
  std::string run_dir;
  std::vector<TimedIncrement> steps;  // the first is zero
};

RecordedMotion record_quickstart(const TempDir& dir) {
  RecordedMotion m;
  m.run_dir = dir.path("run");
  const CommandResult run =
      run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --set duration_s=30 --record --out " + m.run_dir);
  EXPECT_EQ(run.exit_code, 0) << run.out;
  const DiffDriveGeometry g = load_replay_config(m.run_dir + "/replay.yaml").setup.odometry_geometry();
  const OdometryLog ticks = read_odometry_log(m.run_dir + "/log/encoders.txt", {OdometryLogFormat::kTicks, 1.0});
  for (std::size_t i = 0; i < ticks.ticks.size(); ++i) {
    m.steps.push_back({ticks.ticks[i].t_s, i == 0 ? OdometryIncrement{} : wheel_increment(g, ticks.ticks[i - 1], ticks.ticks[i])});
  }
  return m;
}

// Dead reckoning (`estimator`, its YAML) replayed from the run's ticks and
// from `log_text` written as log/<log_name> in `format`.
std::pair<RunResult, RunResult> replay_ticks_and(const TempDir& dir, const RecordedMotion& m, const std::string& estimator,
                                                 const std::string& log_name, const std::string& format,
                                                 const std::string& log_text) {
  dir.write("run/log/" + log_name, log_text);
  std::string config = read_file(m.run_dir + "/replay.yaml");
  // Dead reckoning alone: the sampled estimators draw in their own order.
  config = config.substr(0, config.find("estimators:")) + "estimators:\n  dead_reckoning: " + estimator + "\n" +
           config.substr(config.find("odometry:"));
  const std::string ticks_file = dir.write("run/ticks.yaml", config);
  config.replace(config.find("log/encoders.txt"), 16, "log/" + log_name);
  config.replace(config.find("format: ticks"), 13, "format: " + format);
  const std::string other_file = dir.write("run/" + format + ".yaml", config);
  return {replay_log(load_replay_config(ticks_file)), replay_log(load_replay_config(other_file))};
}

// The same motion logged two ways: as ticks, and as the increments they make.
TEST(Replay, TicksAndTheIncrementsTheyMakeGiveOneDeadReckoningBitForBit) {
  TempDir dir;
  const RecordedMotion motion = record_quickstart(dir);
  std::string increments = "# t ds dtheta\n";
  char line[128];
  for (const TimedIncrement& step : motion.steps) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", step.t_s, step.increment.delta_s_m, step.increment.delta_theta_rad);
    increments += line;
  }
  const auto [from_ticks, from_increments] = replay_ticks_and(dir, motion, "{}", "increments.csv", "increments", increments);
  ASSERT_EQ(from_ticks.estimates[0].trajectory.size(), from_increments.estimates[0].trajectory.size());
  for (std::size_t i = 0; i < from_ticks.estimates[0].trajectory.size(); ++i) {
    const Pose2& a = from_ticks.estimates[0].trajectory[i].pose;
    const Pose2& b = from_increments.estimates[0].trajectory[i].pose;
    ASSERT_EQ(a.x_m, b.x_m) << i;  // the same arithmetic: bit for bit
    ASSERT_EQ(a.theta_rad, b.theta_rad) << i;
  }
  EXPECT_EQ(from_ticks.trajectory_hash, from_increments.trajectory_hash);
}

// Velocities, as a robot that logs (v, ω) at 100 Hz would: the trapezoid
// rule's dead reckoning stays within a centimetre of the ticks' over 30 s.
TEST(Replay, AVelocityLogOfTheSameMotionGivesAlmostTheSameDeadReckoning) {
  TempDir dir;
  const RecordedMotion motion = record_quickstart(dir);
  // Each sample's speeds are those of the interval ending there (a backward difference).
  std::string velocities = "t_s v_m_s omega_rad_s\n";
  char line[128];
  for (std::size_t i = 0; i < motion.steps.size(); ++i) {
    const double dt = i == 0 ? 1.0 : motion.steps[i].t_s - motion.steps[i - 1].t_s;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", motion.steps[i].t_s, motion.steps[i].increment.delta_s_m / dt,
                  motion.steps[i].increment.delta_theta_rad / dt);
    velocities += line;
  }
  const auto [from_ticks, from_velocities] =
      replay_ticks_and(dir, motion, "{integration: arc}", "velocities.csv", "velocities", velocities);
  ASSERT_EQ(from_ticks.estimates[0].trajectory.size(), from_velocities.estimates[0].trajectory.size());
  double worst_m = 0.0;
  for (std::size_t i = 0; i < from_ticks.estimates[0].trajectory.size(); ++i) {
    worst_m = std::max(worst_m, from_ticks.estimates[0].trajectory[i].pose.distance_to(from_velocities.estimates[0].trajectory[i].pose));
  }
  std::printf("[ figure ] velocities against ticks over 30 s: %.4f m at worst\n", worst_m);
  EXPECT_LT(worst_m, 0.01);
  EXPECT_GT(worst_m, 0.0);  // the trapezoid averages neighbouring intervals: not the same arithmetic
}

TEST(ReplayConfig, BadConfigsGetOneLineNamingTheField) {
  TempDir dir;
  const std::string robot = source_path("robots/pioneer3dx.urdf");
  const std::string head = "robot: " + robot + "\nestimators: {dead_reckoning: {}}\n";
  EXPECT_EQ(error_of([&] { load_replay_config(dir.write("a.yaml", head)); }), dir.path("a.yaml") + ":1:1: odometry is required");
  EXPECT_EQ(error_of([&] { load_replay_config(dir.write("b.yaml", head + "odometry: {file: x.csv, format: wheels}\n")); }),
            dir.path("b.yaml") + ":3:33: odometry.format must be 'ticks', 'increments', 'velocities' or 'poses', got 'wheels'");
  EXPECT_EQ(error_of([&] { load_replay_config(dir.write("c.yaml", head + "odometry: {file: x.csv, format: ticks}\ncommands: []\n")); }),
            dir.path("c.yaml") + ":4:11: commands belongs to a simulation: a replay's robot did what its log says");
  EXPECT_EQ(error_of([&] { load_replay_config(dir.write("d.yaml", head + "odometry: {file: x.csv, format: ticks}\nduration_s: 3\n")); }),
            dir.path("d.yaml") + ":4:13: duration_s is not read: a replay lasts as long as its log (end_s stops it earlier)");
  EXPECT_EQ(error_of([&] {
              load_replay_config(dir.write("e.yaml", head + "odometry: {file: x.csv, format: ticks}\n"
                                                            "start: {x: 1, sigma: {x_m: 0.1, y_m: 0.1}}\n"));
            }),
            dir.path("e.yaml") + ":4:22: start.sigma needs x_m, y_m and theta_rad all above 0 (leave sigma out for a start known "
                                 "exactly)");
  EXPECT_EQ(error_of([&] {
              load_replay_config(dir.write("f.yaml", head + "odometry: {file: x.csv, format: ticks}\ntruth: {bag: b.bag}\n"));
            }),
            dir.path("f.yaml") + ":4:8: truth.topic or tf: a bag's truth comes from one topic or from a tf transform");
  // A start's covariance goes to the Gaussian as it starts.
  const ReplayConfig sigma = load_replay_config(dir.write("g.yaml", head + "odometry: {file: x.csv, format: ticks}\n"
                                                                           "start: {sigma: {x_m: 0.1, y_m: 0.2, theta_rad: 0.05}}\n"));
  EXPECT_DOUBLE_EQ(sigma.setup.start_covariance(1, 1), 0.04);
  EXPECT_DOUBLE_EQ(sigma.setup.start_covariance(2, 2), 0.0025);
}

// A log's stamps and a replay's end are bounded, and a long gap is crossed
// at once: neither a first stamp of -1e308 nor a gap of 1e9 s hangs a replay.
TEST(Replay, StampsAndEndAreBoundedAndALongGapIsCrossedAtOnce) {
  TempDir dir;
  const std::string far = dir.write("far.txt", "-1e308 0 0\n0.1 0.2 0\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(far, {OdometryLogFormat::kIncrements, 1.0}); }),
            far + ":1:1: t_s must be a time in seconds within +-1e10 s, got '-1e308' (nanoseconds? divide by 1e9)");
  const std::string nanoseconds = dir.write("ns.txt", "1765900000000000000 0 0\n");
  EXPECT_NE(error_of([&] { read_odometry_log(nanoseconds, {OdometryLogFormat::kIncrements, 1.0}); }).find("nanoseconds?"),
            std::string::npos);
  const std::string long_line = dir.write("long.txt", "0 0 0\n" + std::string(70000, '1') + "\n");
  EXPECT_EQ(error_of([&] { read_odometry_log(long_line, {OdometryLogFormat::kIncrements, 1.0}); }),
            long_line + ":2:1: a line longer than 65536 bytes; not a text log");

  dir.write("gap.txt", "0 0 0\n0.1 0.1 0\n1000000000 0.1 0\n1000000000.1 0.1 0\n");
  const std::string head = "robot: " + source_path("robots/pioneer3dx.urdf") +
                           "\nestimators: {dead_reckoning: {}}\nodometry: {file: gap.txt, format: increments}\n";
  const RunResult result = replay_log(load_replay_config(dir.write("gap.yaml", head)));
  EXPECT_EQ(result.sim_time_s, 1000000000.1);
  ASSERT_EQ(result.estimates.at(0).trajectory.size(), 4u);  // one record a stamp: the grid skips the gap
  EXPECT_EQ(result.estimates.at(0).trajectory.back().t_s, 1000000000.1);

  EXPECT_EQ(error_of([&] { load_replay_config(dir.write("end1.yaml", head + "end_s: 1e308\n")); }),
            dir.path("end1.yaml") + ":4:8: end_s must be >= -1e+10 and <= 1e+10, got 1e308");
  EXPECT_EQ(error_of([&] { replay_log(load_replay_config(dir.write("end2.yaml", head + "end_s: 2e9\n"))); }),
            dir.path("end2.yaml") + ":4:8: end_s (2000000000 s) must lie within the odometry log's stamps, 0 to 1000000000.1 s");
}

}  // namespace
}  // namespace driftlab
