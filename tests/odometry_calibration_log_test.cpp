// SPDX-License-Identifier: Apache-2.0
// Calibrating a robot from what it did: UMBmark's square test (its geometry,
// its solution, the simulated robot built with known Ed and Eb) and the
// maximum-likelihood fit of the error model to logs with known errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "estimators/umbmark.h"
#include "sim/logs/log_replay.h"
#include "sim/logs/odometry_fit.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/run/umbmark_runner.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

constexpr double kSide_m = 4.0;
constexpr double kWheelbase_m = 0.334;

// α and β of a robot with these errors (the inverse of the result's formulas).
double alpha_of(double e_b) { return (M_PI / 2.0) * (1.0 - 1.0 / e_b); }
double beta_of(double e_d) { return kSide_m / ((kWheelbase_m / 2.0) * (e_d + 1.0) / (e_d - 1.0)); }

TEST(Umbmark, AnErrorFreeSquareClosesAndSmallErrorsStopWhereTheFirstOrderGeometrySays) {
  for (const bool cw : {true, false}) {
    const SquareRunEnd stop = square_stop(0.0, 0.0, kSide_m, cw);
    EXPECT_NEAR(stop.x_m, 0.0, 1e-12);
    EXPECT_NEAR(stop.y_m, 0.0, 1e-12);
  }
  // CCW: 2L(β − α)·(1, −1); CW: −2L(β + α)·(1, 1); the rest is second order,
  // a few L·(α + β)² (6.4e-7 m here), while the first-order terms are 3e-3 m.
  const double a = 1e-4, b = 3e-4;
  const double second_order = 10.0 * kSide_m * (a + b) * (a + b);
  const SquareRunEnd ccw = square_stop(a, b, kSide_m, false), cw = square_stop(a, b, kSide_m, true);
  EXPECT_NEAR(ccw.x_m, 2.0 * kSide_m * (b - a), second_order);
  EXPECT_NEAR(ccw.y_m, -2.0 * kSide_m * (b - a), second_order);
  EXPECT_NEAR(cw.x_m, -2.0 * kSide_m * (b + a), second_order);
  EXPECT_NEAR(cw.y_m, -2.0 * kSide_m * (b + a), second_order);
}

TEST(Umbmark, TheExactSolutionRecoversEdAndEbWhereTheFirstOrderFormulasAreOff) {
  const double e_b = 1.02, e_d = 1.005;
  const std::vector<SquareRunEnd> stops = {square_stop(alpha_of(e_b), beta_of(e_d), kSide_m, true),
                                           square_stop(alpha_of(e_b), beta_of(e_d), kSide_m, false)};
  const UmbmarkResult r = umbmark(stops, kSide_m, kWheelbase_m);
  EXPECT_NEAR(r.e_b, e_b, 1e-9);
  EXPECT_NEAR(r.e_d, e_d, 1e-9);
  // Borenstein's linear formulas alone overstate α by 5% at these errors.
  EXPECT_GT(r.alpha_first_order_rad / alpha_of(e_b), 1.04);
  // The correction: c_R/c_L = Ed with their mean 1, and the wheelbase times Eb.
  EXPECT_NEAR(r.right_wheel_scale / r.left_wheel_scale, e_d, 1e-9);
  EXPECT_NEAR(r.right_wheel_scale + r.left_wheel_scale, 2.0, 1e-12);
  EXPECT_NEAR(r.wheel_separation_scale, e_b, 1e-9);
  EXPECT_NEAR(r.e_max_systematic_m, std::hypot(stops[0].x_m, stops[0].y_m), 1e-12);
  EXPECT_THROW(umbmark({stops[0]}, kSide_m, kWheelbase_m), std::invalid_argument);
}

TEST(Umbmark, StopsNoSquareCouldEndAtOrAnErrorNoSmallOneGiveNoCalibration) {
  // Past the 4L of path the odometry drove (1e300 overflowed the centroid
  // into infinite scales); a wheelbase 3.5 times the odometry's; a side or a
  // wheelbase out of bounds. Each refused, never printed as a calibration.
  const SquareRunEnd cw = square_stop(alpha_of(1.01), beta_of(0.998), kSide_m, true);
  const SquareRunEnd ccw = square_stop(alpha_of(1.01), beta_of(0.998), kSide_m, false);
  for (const double x : {4.0 * kSide_m + 0.01, 1e300}) {
    EXPECT_THROW(umbmark({{true, x, 0.0}, ccw}, kSide_m, kWheelbase_m), std::invalid_argument) << x;
  }
  EXPECT_THROW(umbmark({{true, 15.0, 0.0}, {false, 0.0, 15.0}}, kSide_m, kWheelbase_m), std::invalid_argument);
  EXPECT_THROW(umbmark({cw, ccw}, 1e308, kWheelbase_m), std::invalid_argument);
  EXPECT_THROW(umbmark({cw, ccw}, kSide_m, 1e308), std::invalid_argument);
  EXPECT_NO_THROW(umbmark({cw, ccw}, kSide_m, kWheelbase_m));
}

TEST(Umbmark, FromLoggedStopsOnTheCommandLine) {
  TempDir dir;
  const SquareRunEnd cw = square_stop(alpha_of(1.01), beta_of(0.998), kSide_m, true);
  const SquareRunEnd ccw = square_stop(alpha_of(1.01), beta_of(0.998), kSide_m, false);
  char text[256];
  std::snprintf(text, sizeof text, "# stops, m\ncw %.12f %.12f\nccw %.12f %.12f\n", cw.x_m, cw.y_m, ccw.x_m, ccw.y_m);
  const CommandResult r = run_driftlab("umbmark --from " + dir.write("stops.txt", text) + " --wheelbase 0.334");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("Eb = 1.01000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Ed = 0.99800"), std::string::npos) << r.out;
  const CommandResult bad = run_driftlab("umbmark --from " + dir.write("bad.txt", "cw 0.1\n") + " --wheelbase 0.334");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("bad.txt:1:1: expected 'cw X Y' or 'ccw X Y'"), std::string::npos) << bad.out;
}

// A robot built slightly wrong: a Pioneer built with Ed = 1.005 and Eb = 1.02 (encoder
// noise 1.4 mm per metre per wheel), five 4 m squares each way.
TEST(Umbmark, TheSimulatedRobotsEdAndEbAreFoundWithin10PercentAndTheCorrectionCutsTheErrorFivefold) {
  const Scenario scenario = load_scenario(source_path("scenarios/umbmark.yaml"));
  const UmbmarkOutcome outcome = run_umbmark(scenario, {});
  const UmbmarkResult& r = outcome.before.result;
  std::printf("[ figure ] umbmark: Ed %.5f, Eb %.5f; E_max,syst %.4f m -> %.4f m, %.1fx\n", r.e_d, r.e_b,
              r.e_max_systematic_m, outcome.after.result.e_max_systematic_m, outcome.improvement);
  EXPECT_NEAR(r.e_d - 1.0, 0.005, 0.0005);
  EXPECT_NEAR(r.e_b - 1.0, 0.02, 0.002);
  EXPECT_GE(outcome.improvement, 5.0);
}

// fit_drive's odometry errs exactly as its encoders.model says: the fit must
// find kR, kθ, kD within 15% (over seeds 1-100 every one did; two here), the
// systematic scales closely, and the Gaussian pose with the fit must be
// consistent.
TEST(OdometryFit, RecoversTheInjectedErrorModelWithin15Percent) {
  TempDir dir;
  for (const std::uint64_t seed : {1u, 2u}) {
    const std::string folder = dir.path("run" + std::to_string(seed));
    const CommandResult run = run_driftlab("run " + source_path("scenarios/fit_drive.yaml") + " --seed " +
                                           std::to_string(seed) + " --record --out " + folder);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    OdometryFitSettings settings;
    settings.window_s = 0.5;
    settings.systematic = true;
    const OdometryFitReport report = fit_odometry_log(load_replay_config(folder + "/replay.yaml"), settings);
    const ErrorModelFit& f = report.fit;
    std::printf("[ figure ] fit_drive seed %d: kR %.4g, kθ %.4g, kD %.4g, scales %.5f %.5f, NEES %.2f, in95 %.1f%%\n",
                static_cast<int>(seed), f.k_range_m2_per_m.value, f.k_turn_rad2_per_rad.value, f.k_drift_rad2_per_m.value,
                f.distance_scale.value, f.turn_scale.value, report.in_sample.nees_mean, 100.0 * report.in_sample.in_95_fraction);
    EXPECT_NEAR(f.k_range_m2_per_m.value / 2.0e-6, 1.0, 0.15);
    EXPECT_NEAR(f.k_turn_rad2_per_rad.value / 1.0e-5, 1.0, 0.15);
    EXPECT_NEAR(f.k_drift_rad2_per_m.value / 4.0e-5, 1.0, 0.15);
    EXPECT_NEAR(f.distance_scale.value, 1.01, 0.001);
    EXPECT_NEAR(f.turn_scale.value, 0.99, 0.001);
    EXPECT_GT(report.in_sample.nees_mean, 0.5);
    EXPECT_LT(report.in_sample.nees_mean, 9.0);
    EXPECT_GT(report.in_sample.in_95_fraction, 0.75);
  }
}

TEST(OdometryFit, AConfigWithoutTruthIsRefused) {
  TempDir dir;
  const std::string config = dir.write("r.yaml", "robot: " + source_path("robots/pioneer3dx.urdf") +
                                                     "\nodometry: {file: o.csv, format: ticks}\nestimators: {dead_reckoning: {}}\n");
  dir.write("o.csv", "0 0 0\n1 10 10\n");
  try {
    motion_windows(load_replay_config(config), 1.0);
    FAIL() << "fitted without truth";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), config + ": truth: is needed to fit odometry against");
  }
}

}  // namespace
}  // namespace driftlab
