// SPDX-License-Identifier: Apache-2.0
// driftlab fit on logs made the way real ones come: a truth on another clock,
// gaps the velocities were not integrated across, heavy-tailed truth errors,
// and a truth whose heading is the odometry's own. Each log is made here from
// a known error model, so the fit's report can be checked against what is
// known to be in it.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "estimators/dead_reckoning.h"
#include "estimators/statistics.h"
#include "sim/estimator_types/gaussian_type.h"
#include "sim/logs/odometry_fit.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

constexpr double kRange = 2.0e-6, kTurn = 1.0e-5, kDrift = 4.0e-5;

struct LogOptions {
  double truth_ahead_s = 0.0;     // the truth's clock minus the odometry's
  bool velocities = false;        // else increments
  int gaps = 0;                   // stretches of velocities missing, each 2 s
  double outlier_share = 0.0;     // truth samples thrown 5 cm off
  bool heading_from_odometry = false;
  double duration_s = 600.0;
  double drift_second_half_rad_per_m = 0.0;  // a systematic heading drift the odometry gains halfway (a load, a tyre)
  bool turns_only = false;                   // turns in place, no straight stretch (a spin calibration)
  std::uint64_t seed = 7;
  double short_gap_every_s = 0.0;  // velocities: a gap of 0.3 to 0.8 s at a random time in each such stretch
  double slip_share = 0.0;         // steps whose odometry error is five times the model's (a slip)
  bool write_gap_lines = false;    // the short gaps' lines written after all: the same log without its gaps
};

// A robot at 50 Hz driving 3 s straight at up to 0.3 m/s, then turning 2 s
// in place at up to ±0.8 rad/s, over and over (each speed eased in and out
// over half a second); the odometry errs as the notes' model says (kR, kθ,
// kD above), in its increments or in the speeds the increments are the
// trapezoid of; the truth at 100 Hz on its own clock.
std::string write_log(TempDir& dir, const std::string& name, const LogOptions& o) {
  std::mt19937_64 random(o.seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  const double dt = 0.02;
  const auto ease = [](double x, double length) {  // 0 -> 1 -> 0 over [0, length], half a second each way
    const double up = std::min(1.0, std::min(x, length - x) / 0.5);
    return up <= 0.0 ? 0.0 : std::sin(0.5 * M_PI * up) * std::sin(0.5 * M_PI * up);
  };
  const auto speeds = [&](double t, double* v, double* w) {
    const double phase = std::fmod(t, 5.0);
    const int turn = static_cast<int>(t / 5.0) % 2 ? 1 : -1;
    *v = phase < 3.0 && !o.turns_only ? 0.3 * ease(phase, 3.0) : 0.0;
    *w = phase < 3.0 ? 0.0 : 0.8 * turn * ease(phase - 3.0, 2.0);
  };
  std::string odometry, truth;
  Pose2 true_pose, odometry_pose;
  std::vector<std::pair<double, Pose2>> true_path{{0.0, true_pose}};
  std::vector<double> odometry_heading{0.0};
  char line[200];
  std::snprintf(line, sizeof line, "%.9f 0 0\n", 0.0);
  odometry += line;
  double v_before = 0.0, w_before = 0.0, v_odo_before = 0.0, w_odo_before = 0.0;
  std::vector<std::pair<double, double>> short_gaps;  // [from, to) of each
  for (double from = 0.0; o.short_gap_every_s > 0.0 && from + o.short_gap_every_s < o.duration_s; from += o.short_gap_every_s) {
    const double at = from + 1.0 + uniform(random) * (o.short_gap_every_s - 2.0);
    short_gaps.push_back({at, at + 0.3 + 0.5 * uniform(random)});
  }
  for (int i = 1; i * dt <= o.duration_s + 1e-9; ++i) {
    const double t = i * dt;
    double v, w;
    speeds(t, &v, &w);
    // The true motion is the trapezoid of the true speeds; the odometry's speeds err so that its steps err as the model says.
    const double ds = 0.5 * (v_before + v) * dt, dtheta = 0.5 * (w_before + w) * dt;
    const double slip = o.slip_share > 0.0 && uniform(random) < o.slip_share ? 5.0 : 1.0;
    const double v_odo = v + slip * normal(random) * std::sqrt(kRange * std::abs(v) * dt) / dt;
    const double drift = t > 0.5 * o.duration_s ? o.drift_second_half_rad_per_m * v : 0.0;
    const double w_odo = w + drift + slip * normal(random) * std::sqrt(kTurn * std::abs(w) * dt + kDrift * std::abs(v) * dt) / dt;
    const double ds_odo = 0.5 * (v_odo_before + v_odo) * dt, dtheta_odo = 0.5 * (w_odo_before + w_odo) * dt;
    v_before = v, w_before = w, v_odo_before = v_odo, w_odo_before = w_odo;
    true_pose = integrate_increment(true_pose, ds, dtheta, OdometryIntegration::kArc);
    odometry_pose = integrate_increment(odometry_pose, ds_odo, dtheta_odo, OdometryIntegration::kArc);
    true_path.push_back({t, true_pose});
    odometry_heading.push_back(odometry_pose.theta_rad);
    bool missing = false;
    for (int g = 1; g <= o.gaps; ++g) missing = missing || (t > 60.0 * g && t < 60.0 * g + 2.0);
    for (const auto& [from, to] : short_gaps) missing = missing || (!o.write_gap_lines && t > from && t < to);
    if (missing) continue;
    if (o.velocities) {
      std::snprintf(line, sizeof line, "%.9f %.12g %.12g\n", t, v_odo, w_odo);
    } else {
      std::snprintf(line, sizeof line, "%.9f %.12g %.12g\n", t, ds_odo, dtheta_odo);
    }
    odometry += line;
  }
  // The truth at 100 Hz, interpolated on the true path, stamped on its own clock.
  for (std::size_t i = 0; i + 1 < true_path.size(); ++i) {
    for (double u : {0.0, 0.5}) {
      const double t = true_path[i].first + u * dt;
      const Pose2& a = true_path[i].second;
      const Pose2& b = true_path[i + 1].second;
      Pose2 p{a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m), wrap_angle(a.theta_rad + u * wrap_angle(b.theta_rad - a.theta_rad))};
      if (o.heading_from_odometry) p.theta_rad = odometry_heading[i];
      if (u == 0.0 && o.outlier_share > 0.0 && uniform(random) < o.outlier_share) p.x_m += 0.05;
      if (o.heading_from_odometry && u != 0.0) continue;  // the odometry's heading only at its own stamps
      std::snprintf(line, sizeof line, "%.9f %.12g %.12g %.12g\n", t + o.truth_ahead_s, p.x_m, p.y_m, p.theta_rad);
      truth += line;
    }
  }
  dir.write(name + "_odometry.txt", odometry);
  dir.write(name + "_truth.txt", truth);
  return dir.write(name + ".yaml", "name: " + name + "\nrobot: " + source_path("robots/pioneer3dx.urdf") +
                                       "\nstart: {x: 0, y: 0, theta: 0}\nodometry: {file: " + name + "_odometry.txt, format: " +
                                       (o.velocities ? "velocities" : "increments") + "}\ntruth: {file: " + name +
                                       "_truth.txt}\nestimators: {dead_reckoning: {}}\n");
}

double ratio(const FittedParameter& p, double truth) { return p.value / truth; }

// A truth 0.12 s ahead: the offset is found within its interval, and fitting
// with it applied finds the model; the window lengths agree.
TEST(FitOnRealLogs, FindsTheClockOffsetAndFitsOnceItIsApplied) {
  TempDir dir;
  LogOptions o;
  o.truth_ahead_s = 0.12;
  const ReplayConfig config = load_replay_config(write_log(dir, "offset", o));
  const TimeOffsetEstimate offset = estimate_time_offset(config);
  ASSERT_TRUE(offset.estimated) << offset.why_not;
  std::printf("[ figure ] offset 0.12 s estimated as %.4f s [%.4f, %.4f]\n", offset.value_s, offset.low_s, offset.high_s);
  EXPECT_LE(offset.low_s, 0.12);
  EXPECT_GE(offset.high_s, 0.12);
  EXPECT_LT(offset.high_s - offset.low_s, 0.02);
  OdometryFitSettings settings;
  settings.window_s = 1.0;
  const OdometryFitReport unaligned = fit_odometry_log(config, settings);
  settings.time_offset_auto = true;
  const OdometryFitReport aligned = fit_odometry_log(config, settings);
  EXPECT_NEAR(aligned.applied_time_offset_s, offset.value_s, 1e-12);
  std::printf("[ figure ] kR ratio unaligned %.2f, aligned %.2f\n", ratio(unaligned.fit.k_range_m2_per_m, kRange),
              ratio(aligned.fit.k_range_m2_per_m, kRange));
  EXPECT_GT(ratio(unaligned.fit.k_turn_rad2_per_rad, kTurn), 3.0);  // 0.12 s of a 0.8 rad/s turn is 0.1 rad of error
  EXPECT_NEAR(ratio(aligned.fit.k_range_m2_per_m, kRange), 1.0, 0.15);
  EXPECT_NEAR(ratio(aligned.fit.k_turn_rad2_per_rad, kTurn), 1.0, 0.2);
  EXPECT_NEAR(ratio(aligned.fit.k_drift_rad2_per_m, kDrift), 1.0, 0.2);
  EXPECT_TRUE(aligned.window_lengths_agree) << aligned.window_lengths_differ;
  EXPECT_FALSE(unaligned.window_lengths_agree);
  EXPECT_GT(aligned.in_sample.in_band, 0.85);
  EXPECT_NEAR(aligned.in_sample.in_band + aligned.in_sample.below_band + aligned.in_sample.above_band, 1.0, 1e-12);
  EXPECT_NE(aligned.report("offset.yaml").find("clocks: the truth's runs 0.1"), std::string::npos) << aligned.report("offset.yaml");
}

// Velocities with 2 s holes: a window across one holds motion nobody
// measured; left out, they do not inflate kR.
TEST(FitOnRealLogs, WindowsAcrossAnUnintegratedGapAreLeftOutAndCounted) {
  TempDir dir;
  LogOptions o;
  o.velocities = true;
  o.gaps = 9;
  const ReplayConfig config = load_replay_config(write_log(dir, "gaps", o));
  std::size_t across = 0;
  const std::vector<MotionWindow> windows = motion_windows(config, 1.0, &across);
  EXPECT_EQ(across, 9u);
  OdometryFitSettings settings;
  const OdometryFitReport report = fit_odometry_log(config, settings);
  EXPECT_EQ(report.windows_across_gaps, 9u);
  EXPECT_NE(report.report("gaps.yaml").find("9 windows left out: each spans a gap"), std::string::npos);
  EXPECT_NE(report.report("gaps.yaml").find("gaps: 9 in the velocities longer than max_gap_s, not integrated (each a break)"),
            std::string::npos) << report.report("gaps.yaml");
  EXPECT_NEAR(ratio(report.fit.k_range_m2_per_m, kRange), 1.0, 0.2);
}

// One truth sample in fifty thrown 5 cm: heavy tails, which the report
// names, and the robust fit sees through.
TEST(FitOnRealLogs, HeavyTailsAreReportedAndTheRobustFitSeesThroughThem) {
  TempDir dir;
  LogOptions o;
  o.outlier_share = 0.02;
  const ReplayConfig config = load_replay_config(write_log(dir, "tails", o));
  OdometryFitSettings settings;
  const OdometryFitReport plain = fit_odometry_log(config, settings);
  settings.robust = true;
  const OdometryFitReport robust = fit_odometry_log(config, settings);
  std::printf("[ figure ] kR ratio plain %.2f (kurtosis %.1f), robust %.2f (%zu trimmed)\n",
              ratio(plain.fit.k_range_m2_per_m, kRange), plain.fit.range_spread.excess_kurtosis,
              ratio(robust.fit.k_range_m2_per_m, kRange), robust.fit.range_spread.trimmed);
  EXPECT_GT(plain.fit.range_spread.excess_kurtosis, 3.0);
  EXPECT_GT(ratio(plain.fit.k_range_m2_per_m, kRange), 3.0);
  EXPECT_NEAR(ratio(robust.fit.k_range_m2_per_m, kRange), 1.0, 0.3);
  EXPECT_GT(robust.fit.range_spread.trimmed, 0u);
  EXPECT_NE(plain.report("tails.yaml").find("heavy-tailed"), std::string::npos);
  // The residuals of a log that follows the model are not heavy-tailed.
  const OdometryFitReport clean = fit_odometry_log(load_replay_config(write_log(dir, "clean", {})), {});
  EXPECT_LT(std::abs(clean.fit.range_spread.excess_kurtosis), 0.5);
  EXPECT_NEAR(clean.fit.range_spread.std_dev, 1.0, 0.1);
  EXPECT_NEAR(clean.fit.heading_spread.beyond_2, 0.0455, 0.015);
}

// A data set whose truth heading is the odometry's: kθ and kD cannot be
// fitted, and the fit says so rather than report 1e-24 and a block to paste;
// nor can the clocks' offset, which the turn rates would otherwise give.
TEST(FitOnRealLogs, ATruthHeadingTakenFromTheOdometryIsRefusedWithItsReason) {
  TempDir dir;
  LogOptions o;
  o.heading_from_odometry = true;
  const ReplayConfig config = load_replay_config(write_log(dir, "derived", o));
  const OdometryFitReport report = fit_odometry_log(config, {});
  EXPECT_FALSE(report.fit.heading_fitted);
  EXPECT_TRUE(std::isnan(report.fit.k_turn_rad2_per_rad.value));
  EXPECT_NE(report.fit.heading_not_fitted_because.find("follows the odometry's"), std::string::npos);
  EXPECT_FALSE(report.in_sample.checked);
  // Nor is a clock offset reported from a heading that is the odometry's own.
  EXPECT_FALSE(report.time_offset.estimated);
  EXPECT_NE(report.report("derived.yaml").find("their offset was not estimated (the truth's heading is the odometry's own"),
            std::string::npos) << report.report("derived.yaml");
  const std::string block = report.yaml_block("derived.yaml");
  EXPECT_EQ(block.find("error_model:"), std::string::npos) << block;
  EXPECT_NE(block.find("kθ and kD were not fitted"), std::string::npos) << block;
}

// All three at once, as a real log has them. Misaligned, the offset sets
// every window's error and hides the tails: the report says the clocks are
// apart and what to do. Aligned, it names the tails; trimmed too, the fit
// finds the model.
TEST(FitOnRealLogs, ALogWithGapsAClockOffsetAndHeavyTailsIsReportedPlainly) {
  TempDir dir;
  LogOptions o;
  o.velocities = true;
  o.gaps = 5;
  o.truth_ahead_s = 0.08;
  o.outlier_share = 0.02;
  const ReplayConfig config = load_replay_config(write_log(dir, "real", o));
  const std::string misaligned = fit_odometry_log(config, {}).report("real.yaml");
  EXPECT_NE(misaligned.find("5 windows left out: each spans a gap"), std::string::npos) << misaligned;
  EXPECT_NE(misaligned.find("clocks: the truth's runs 0.0"), std::string::npos) << misaligned;
  EXPECT_NE(misaligned.find("the offset is not applied"), std::string::npos) << misaligned;
  OdometryFitSettings settings;
  settings.time_offset_auto = true;
  const OdometryFitReport aligned = fit_odometry_log(config, settings);
  const std::string text = aligned.report("real.yaml");
  EXPECT_EQ(text.find("the offset is not applied"), std::string::npos) << text;
  EXPECT_NE(text.find("heavy-tailed"), std::string::npos) << text;
  EXPECT_NEAR(aligned.applied_time_offset_s, 0.08, 0.001);
  settings.robust = true;
  const OdometryFitReport fitted = fit_odometry_log(config, settings);
  std::printf("[ figure ] gaps, offset and tails: kR %.2f, kθ %.2f, kD %.2f of the truth\n", ratio(fitted.fit.k_range_m2_per_m, kRange),
              ratio(fitted.fit.k_turn_rad2_per_rad, kTurn), ratio(fitted.fit.k_drift_rad2_per_m, kDrift));
  EXPECT_NEAR(ratio(fitted.fit.k_range_m2_per_m, kRange), 1.0, 0.3);
  EXPECT_NEAR(ratio(fitted.fit.k_turn_rad2_per_rad, kTurn), 1.0, 0.3);
  EXPECT_NEAR(ratio(fitted.fit.k_drift_rad2_per_m, kDrift), 1.0, 0.3);
}

// The command line: --time-offset auto applies the estimate, --plot draws a
// PNG, --robust says its method; a --time-offset that is not one is one line.
TEST(FitOnRealLogs, TheCommandLineAppliesTheOffsetAndDrawsTheResiduals) {
  TempDir dir;
  LogOptions o;
  o.truth_ahead_s = 0.12;
  o.duration_s = 200.0;
  const std::string config = write_log(dir, "cli", o);
  const CommandResult fit = run_driftlab("fit " + config + " --robust --time-offset auto --plot " + dir.path("r.png") +
                                         " --out " + dir.path("model.yaml"));
  ASSERT_EQ(fit.exit_code, 0) << fit.out;
  EXPECT_NE(fit.out.find("applied: 0.1"), std::string::npos) << fit.out;
  EXPECT_NE(fit.out.find("robust: 3σ trimming"), std::string::npos) << fit.out;
  EXPECT_EQ(read_file(dir.path("r.png")).rfind("\x89PNG", 0), 0u);
  EXPECT_NE(read_file(dir.path("model.yaml")).find("time_offset_s: 0.1"), std::string::npos);
  // Its own plot it replaces; a PNG of the user's, which begins as every PNG does, it does not.
  EXPECT_EQ(run_driftlab("fit " + config + " --plot " + dir.path("r.png")).exit_code, 0);
  const std::string mine = dir.write("mine.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\0IEND\xae\x42\x60\x82", 20));
  const CommandResult refused = run_driftlab("fit " + config + " --plot " + mine);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find(mine + ": exists and is not a file driftlab wrote"), std::string::npos) << refused.out;
  EXPECT_EQ(read_file(mine).size(), 20u);
  const CommandResult bad = run_driftlab("fit " + config + " --time-offset soon");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("--time-offset must be auto or seconds within ±1e10, got 'soon'"), std::string::npos) << bad.out;
}

// The model is checked on blocks of the log it was not fitted on (5-fold
// by time): on a log that errs as one model says, it holds there too, and
// the block to paste says so.
TEST(FitOnRealLogs, TheModelIsCheckedOnBlocksItWasNotFittedOnAndHoldsThere) {
  TempDir dir;
  const ReplayConfig config = load_replay_config(write_log(dir, "held", LogOptions{}));
  OdometryFitSettings settings;
  settings.systematic = true;
  const OdometryFitReport report = fit_odometry_log(config, settings);
  const HeldOutCheck& held = report.held_out;
  std::printf("[ figure ] held out (5-fold): NEES mean %.3f, in band %.1f%%, above %.1f%%, in ellipse %.1f%%; in sample: "
              "NEES mean %.3f, in band %.1f%%\n", held.pooled.nees_mean, 100.0 * held.pooled.in_band,
              100.0 * held.pooled.above_band, 100.0 * held.pooled.in_95_fraction, report.in_sample.nees_mean,
              100.0 * report.in_sample.in_band);
  EXPECT_EQ(held.folds, 5);
  EXPECT_EQ(held.folds_checked, 5);
  EXPECT_TRUE(held.holds) << held.fails_because;
  EXPECT_GT(held.pooled.in_band, 0.85);
  EXPECT_GT(held.pooled.samples, 500u);  // 600 s at the replay's 0.1 s record period, in five blocks
  EXPECT_NE(report.report("held.yaml").find("held out (5-fold by time, 5 of 5 blocks)"), std::string::npos)
      << report.report("held.yaml");
  EXPECT_NE(report.yaml_block("held.yaml").find("# held out (5-fold by time): NEES mean"), std::string::npos);
  EXPECT_NE(report.yaml_block("held.yaml").find("it holds"), std::string::npos);
  // With --systematic, the correction's 1σ as a prior for the augmented Gaussian pose.
  EXPECT_NE(report.yaml_block("held.yaml").find("# systematic_prior: {distance_scale_sigma: "), std::string::npos);
  // The intervals are the block bootstrap's.
  EXPECT_TRUE(report.bootstrap.applied);
  EXPECT_NE(report.report("held.yaml").find("a block bootstrap over time"), std::string::npos);
}

// A heading drift the odometry gains halfway (4 mrad a metre): fitted on
// the first half, the model claims far less heading error than the second
// half shows; fit says so, the block to paste carries the warning, and the
// command exits 1. The check on the data it was fitted on sees the miss too,
// halved: there the fit's mean drift splits the difference between the halves.
TEST(FitOnRealLogs, ASystematicErrorThatChangesHalfwayFailsOnHeldOutData) {
  TempDir dir;
  LogOptions o;
  o.drift_second_half_rad_per_m = 0.004;
  const std::string file = write_log(dir, "drifts", o);
  const ReplayConfig config = load_replay_config(file);
  OdometryFitSettings settings;
  settings.systematic = true;
  settings.validation = FitValidation::kFirstHalf;
  const OdometryFitReport report = fit_odometry_log(config, settings);
  const HeldOutCheck& held = report.held_out;
  std::printf("[ figure ] drift from halfway: held out (first half against second): NEES mean %.1f, above band %.1f%%, in "
              "ellipse %.1f%%; in sample: NEES mean %.2f, in band %.1f%%\n", held.pooled.nees_mean,
              100.0 * held.pooled.above_band, 100.0 * held.pooled.in_95_fraction, report.in_sample.nees_mean,
              100.0 * report.in_sample.in_band);
  EXPECT_EQ(held.folds_checked, 1);
  EXPECT_FALSE(held.holds);
  EXPECT_GT(held.pooled.above_band, 0.5);  // 64.8%
  EXPECT_GT(held.pooled.above_band, report.in_sample.above_band);
  EXPECT_GT(held.pooled.nees_mean, 2.0 * report.in_sample.nees_mean);  // 22.9 against 10.3
  EXPECT_NE(report.yaml_block("drifts.yaml").find("# WARNING: this model FAILS on held-out data"), std::string::npos);
  const CommandResult fit = run_driftlab("fit " + file + " --systematic --validate first-half");
  EXPECT_EQ(fit.exit_code, 1) << fit.out;
  EXPECT_NE(fit.out.find("the model FAILS on data it was not fitted on"), std::string::npos) << fit.out;
  for (const char* bad : {"kfold:1", "kfold:21", "kfold:x", "kfold:", "halves"}) {
    const CommandResult refused = run_driftlab("fit " + file + " --validate " + bad);
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.out.find("--validate must be kfold, kfold:K (K from 2 to 20), first-half or none"), std::string::npos)
        << refused.out;
  }
  EXPECT_EQ(run_driftlab("fit " + file + " --validate none").exit_code, 0);
}

// A log that only turns in place (a spin calibration): kθ (and the turn
// scale) from its turning windows; kR and kD it cannot give, and the report
// says why in the words of the motion, not of the fit's internals; no block
// to paste, since a model needs all three.
TEST(FitOnRealLogs, ALogOfTurnsInPlaceOnlyFitsKThetaAndSaysWhyNotTheRest) {
  TempDir dir;
  LogOptions o;
  o.turns_only = true;
  const ReplayConfig config = load_replay_config(write_log(dir, "spins", o));
  OdometryFitSettings settings;
  settings.systematic = true;
  const OdometryFitReport report = fit_odometry_log(config, settings);
  const ErrorModelFit& f = report.fit;
  std::printf("[ figure ] turns only: kθ %.4g [%.4g, %.4g] (true %.4g), turn scale %.6f\n", f.k_turn_rad2_per_rad.value,
              f.k_turn_rad2_per_rad.low, f.k_turn_rad2_per_rad.high, kTurn, f.turn_scale.value);
  EXPECT_TRUE(f.turn_fitted);
  EXPECT_FALSE(f.range_fitted);
  EXPECT_FALSE(f.drift_fitted);
  EXPECT_FALSE(f.complete());
  EXPECT_NEAR(ratio(f.k_turn_rad2_per_rad, kTurn), 1.0, 0.2);
  EXPECT_LE(f.k_turn_rad2_per_rad.low, kTurn);
  EXPECT_GE(f.k_turn_rad2_per_rad.high, kTurn);
  EXPECT_NEAR(f.turn_scale.value, 1.0, 1e-3);  // this odometry has no turn scale error
  EXPECT_TRUE(std::isnan(f.k_range_m2_per_m.value));
  EXPECT_TRUE(std::isnan(f.k_drift_rad2_per_m.value));
  const std::string text = report.report("spins.yaml");
  EXPECT_NE(text.find("kR                     not fitted: the log never drives straight"), std::string::npos) << text;
  EXPECT_NE(text.find("kD                     not fitted: no window travels"), std::string::npos) << text;
  EXPECT_EQ(text.find("fit_error_model"), std::string::npos) << text;
  EXPECT_NE(text.find("the Gaussian pose was not checked: it needs kR, kθ and kD"), std::string::npos) << text;
  const std::string block = report.yaml_block("spins.yaml");
  EXPECT_EQ(block.find("error_model:"), std::string::npos) << block;
  EXPECT_NE(block.find("not a whole model: kθ = "), std::string::npos) << block;
  EXPECT_NE(block.find("# kR was not fitted: the log never drives straight"), std::string::npos) << block;
}

// A drift of 10 mrad a metre gained halfway, replayed with the model the
// robot had before it (no drift) in a plain Gaussian pose and in an
// augmented one whose drift may wander (a random walk of 4e-6 (rad/m)² a
// metre, no prior): the plain one's heading grows overconfident once the
// drift sets in (measured: NEES mean 28.6; its position ellipse, which the
// heading error has not yet left, still holds the truth); the augmented
// one's covariance grows with what the drift could have become (3.27, inside
// the 3-dof χ² band).
TEST(FitOnRealLogs, AnAugmentedGaussianPoseWhoseDriftMayWanderStaysConsistentWhenTheDriftChanges) {
  TempDir dir;
  LogOptions o;
  o.drift_second_half_rad_per_m = 0.01;
  ReplayConfig config = load_replay_config(write_log(dir, "wanders", o));
  EstimatorConfig plain;
  plain.name = "plain";
  plain.type = &gaussian_estimator_type();
  plain.settings = GaussianTypeSettings{OdometryCorrection{}, OdometryErrorModel{kRange, kTurn, kDrift}, std::nullopt};
  EstimatorConfig augmented = plain;
  augmented.name = "augmented";
  SystematicErrorPrior walk;
  walk.drift_walk_rad2_per_m3 = 4e-6;
  augmented.settings = GaussianTypeSettings{OdometryCorrection{}, OdometryErrorModel{kRange, kTurn, kDrift}, walk};
  config.setup.estimators = {plain, augmented};
  const RunResult result = replay_log(config);
  const TrajectoryMetrics& p = result.estimates.at(0).metrics;
  const TrajectoryMetrics& a = result.estimates.at(1).metrics;
  std::printf("[ figure ] drift from halfway: plain NEES mean %.1f, inside its ellipse %.1f%%; augmented (drift walk) %.2f, "
              "%.1f%%\n", p.nees_mean, 100.0 * p.in_95_ellipse_fraction, a.nees_mean, 100.0 * a.in_95_ellipse_fraction);
  EXPECT_GT(p.nees_mean, 9.35);  // above the 3-dof χ² band (97.5%)
  EXPECT_LT(a.nees_mean, 9.35);
  EXPECT_GT(a.nees_mean, 0.5);
  EXPECT_GT(a.in_95_ellipse_fraction, 0.9);
}

// A robot at 50 Hz whose speeds ease in and out, with a gap of 0.3 to 0.8 s
// every 20 s (780 gaps over 20 logs of 800 s): the error each bridge makes
// against the speeds the log lost, standardized by the σ it carries. The
// bridge's variance is the mean square of the same bridge's errors over
// the stretches around the gap; alone, that holds on average (mean z² 1.04
// for Δs and 0.99 for Δθ) but a gap in a turn's easing errs by more than
// its σ and one in a steady drive by less, so that only 87.6% and 88.8% of
// the errors lay within ±1.96σ. Widened until ±1.96σ holds 95% of the
// stretches' errors, 96.8% and 95.4% do (mean z² 0.75: cautious). Were the
// share truly 95%, one below 93% among 780 would come with p < 0.5%.
TEST(FitOnRealLogs, ABridgedGapsNinetyFivePercentIntervalHoldsTheErrorsItMakes) {
  double sum_s = 0.0, sum_theta = 0.0;
  std::size_t gaps = 0, inside_s = 0, inside_theta = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    TempDir dir;
    LogOptions o;
    o.seed = seed;
    o.velocities = true;
    o.short_gap_every_s = 20.0;
    o.slip_share = 0.02;
    o.duration_s = 800.0;
    write_log(dir, "gaps", o);
    o.write_gap_lines = true;
    write_log(dir, "whole", o);
    const OdometryLog bridged = read_odometry_log(dir.path("gaps_odometry.txt"), {OdometryLogFormat::kVelocities, 1.0});
    const OdometryLog whole = read_odometry_log(dir.path("whole_odometry.txt"), {OdometryLogFormat::kVelocities, 1.0});
    EXPECT_TRUE(whole.bridged.empty());
    std::size_t at = 0;
    for (std::size_t i : bridged.bridged) {
      const double from = bridged.increments[i - 1].t_s, to = bridged.increments[i].t_s;
      double lost_s = 0.0, lost_theta = 0.0;  // what the lost lines' speeds give over the gap
      while (at < whole.increments.size() && whole.increments[at].t_s <= from) ++at;
      for (; at < whole.increments.size() && whole.increments[at].t_s <= to; ++at) {
        lost_s += whole.increments[at].increment.delta_s_m;
        lost_theta += whole.increments[at].increment.delta_theta_rad;
      }
      const OdometryIncrement& b = bridged.increments[i].increment;
      const double z_s = (lost_s - b.delta_s_m) / std::sqrt(b.added.s_m2);
      const double z_theta = (lost_theta - b.delta_theta_rad) / std::sqrt(b.added.theta_rad2);
      sum_s += z_s * z_s, sum_theta += z_theta * z_theta;
      inside_s += std::abs(z_s) <= 1.959963984540054, inside_theta += std::abs(z_theta) <= 1.959963984540054;
      ++gaps;
    }
  }
  std::printf("[ figure ] %zu bridged gaps: mean z² of Δs %.3f, of Δθ %.3f; inside ±1.96σ %.1f%% and %.1f%%\n", gaps,
              sum_s / static_cast<double>(gaps), sum_theta / static_cast<double>(gaps), 100.0 * inside_s / gaps,
              100.0 * inside_theta / gaps);
  EXPECT_EQ(gaps, 780u);
  EXPECT_GT(static_cast<double>(inside_s) / static_cast<double>(gaps), 0.93);
  EXPECT_GT(static_cast<double>(inside_theta) / static_cast<double>(gaps), 0.93);
  EXPECT_LT(sum_s / static_cast<double>(gaps), 1.0);  // cautious, not overconfident, on average
  EXPECT_LT(sum_theta / static_cast<double>(gaps), 1.0);
  EXPECT_GT(sum_s / static_cast<double>(gaps), 0.5);  // nor needlessly wide
  EXPECT_GT(sum_theta / static_cast<double>(gaps), 0.5);
}

// The held-out figures of a fit on a log's first part, over seeds.
struct HeldOutFigures {
  double plain_nees_mean = 0.0, augmented_nees_mean = 0.0;
  double plain_inside = 0.0, augmented_inside = 0.0;  // records whose NEES lies inside the 3-dof 95% region
};

// Each seed's log, as a real one comes: velocities at 50 Hz with a gap of
// 0.3 to 0.8 s every 20 s, a truth 0.08 s ahead, slips (1 step in 50 errs
// five times the model), and a heading drift of 2 mrad a metre from
// halfway. Fitted (--systematic --time-offset auto) on its first 600 s,
// which hold the first 200 s of the drift; the rest replayed with the fit:
// the Gaussian pose, and the augmented one with the fit's systematic_prior.
// `max_gap_s` below 0.3 s makes every gap a break instead of a bridge.
HeldOutFigures held_out_over_seeds(int seeds, const std::string& max_gap) {
  HeldOutFigures out;
  double records = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    TempDir dir;
    LogOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.velocities = true;
    o.short_gap_every_s = 20.0;
    o.slip_share = 0.02;
    o.truth_ahead_s = 0.08;
    o.drift_second_half_rad_per_m = 0.002;
    o.duration_s = 800.0;
    write_log(dir, "all", o);
    std::string first, rest;
    std::istringstream lines(read_file(dir.path("all_odometry.txt")));
    for (std::string line; std::getline(lines, line);) (std::stod(line) <= 600.0 ? first : rest) += line + "\n";
    dir.write("first.txt", first);
    dir.write("rest.txt", rest);
    const std::string robot = "robot: " + source_path("robots/pioneer3dx.urdf") + "\n";
    const auto odometry = [&](const std::string& file) { return "odometry: {file: " + file + ", format: velocities" + max_gap + "}\n"; };
    const ReplayConfig fit_config = load_replay_config(dir.write(
        "first.yaml", "name: first\n" + robot + "start: {x: 0, y: 0, theta: 0}\n" +
                          odometry("first.txt") +
                          "truth: {file: all_truth.txt}\nestimators: {dead_reckoning: {}}\n"));
    OdometryFitSettings settings;
    settings.systematic = true;
    settings.time_offset_auto = true;
    const OdometryFitReport report = fit_odometry_log(fit_config, settings);
    if (max_gap.empty()) {
      EXPECT_NE(report.report("first.yaml").find("gaps: " + std::to_string(report.gaps.bridged) + " in the velocities (steps over 0.06 s) bridged"),
                std::string::npos) << report.report("first.yaml");
      EXPECT_EQ(report.gaps.bridged, 30u);  // one in each 20 s of the 600
    }
    // The block to paste, as a user pastes it: the model, the correction and the prior (its commented line).
    const std::string block = report.yaml_block("first.yaml");
    std::string model;
    for (const char* key : {"error_model: ", "correction: ", "systematic_prior: "}) {
      const std::size_t at = block.find(key);
      EXPECT_NE(at, std::string::npos) << key << " in " << block;
      model += std::string(key) + block.substr(at + std::strlen(key), block.find('\n', at) - at - std::strlen(key)) + ", ";
    }
    const std::size_t prior_at = model.find("systematic_prior: ");
    char truth[160];
    std::snprintf(truth, sizeof truth, "truth: {file: all_truth.txt, time_offset_s: %.9g}\n", report.applied_time_offset_s);
    const std::string config = "name: rest\n" + robot + odometry("rest.txt") + truth +
                               "estimators:\n  plain: {type: gaussian, " + model.substr(0, prior_at - 2) + "}\n" +
                               "  augmented: {type: gaussian, " + model.substr(0, model.size() - 2) + "}\n";
    const RunResult result = replay_log(load_replay_config(dir.write("rest.yaml", config)));
    for (const EstimateResult& e : result.estimates) {
      double sum = 0.0, inside = 0.0;
      for (double x : e.nees) {
        if (std::isfinite(x)) sum += x;
        inside += x <= chi_square_quantile(0.95, 3.0);  // NaN (degenerate) lies outside
      }
      (e.name == "plain" ? out.plain_nees_mean : out.augmented_nees_mean) += sum;
      (e.name == "plain" ? out.plain_inside : out.augmented_inside) += inside;
      if (e.name == "plain") records += static_cast<double>(e.nees.size());
    }
  }
  for (double* x : {&out.plain_nees_mean, &out.augmented_nees_mean, &out.plain_inside, &out.augmented_inside}) *x /= records;
  return out;
}

// The whole thing, over 20 seeds (4,000 held-out records of 200 s each).
// A held-out replay is one path of a random walk: its records' NEES rise
// and fall together, so the figures are pooled over seeds. Measured:
// augmented NEES mean 3.67 and 92.2% of the records inside the 95% region
// (plain 3.70, 92.1%); the goal is a mean in [2, 4.5] and 90%.
// With the bridges' variance their plain mean square (not widened to their
// 95% interval), 4.52 and 87.9%; with the gaps as breaks, as before they
// were bridged, a NEES mean in the thousands.
TEST(FitOnRealLogs, AModelFittedOnTheFirstPartPredictsTheRestAcrossGapsSlipsAClockOffsetAndAChangedDrift) {
  const HeldOutFigures bridged = held_out_over_seeds(20, "");
  std::printf("[ figure ] held out over 20 seeds: augmented NEES mean %.3f, %.1f%% inside the 95%% region; plain %.3f, "
              "%.1f%%\n", bridged.augmented_nees_mean, 100.0 * bridged.augmented_inside, bridged.plain_nees_mean,
              100.0 * bridged.plain_inside);
  EXPECT_GE(bridged.augmented_nees_mean, 2.0);
  EXPECT_LE(bridged.augmented_nees_mean, 4.5);
  EXPECT_GE(bridged.augmented_inside, 0.90);
  EXPECT_LE(bridged.augmented_nees_mean, bridged.plain_nees_mean);
  const HeldOutFigures broken = held_out_over_seeds(5, ", max_gap_s: 0.2");
  std::printf("[ figure ] the same with every gap a break (5 seeds): augmented NEES mean %.0f, %.1f%% inside\n",
              broken.augmented_nees_mean, 100.0 * broken.augmented_inside);
  EXPECT_GT(broken.augmented_nees_mean, 100.0);
  EXPECT_LT(broken.augmented_inside, 0.3);
}

}  // namespace
}  // namespace driftlab
