// SPDX-License-Identifier: Apache-2.0
// The notes' error model against the simulator: calibrated in simulation
// (§1.4.6), the Gaussian pose's uncertainty must cover its error.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "estimators/statistics.h"
#include "estimators/augmented_gaussian_pose.h"
#include "sim/estimator_types/gaussian_type.h"
#include "sim/estimator_types/samples_type.h"
#include "sim/run/odometry_calibration.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;

TEST(SimulatedCalibration, RecoversTheErrorModelOfTheEncoderNoise) {
  // Each wheel's distance has variance k·|distance| (the encoders' noise), so
  // Eq 1.1 gives kR = k/2 for straight moves, kD = 2k/d² for their heading,
  // and kθ = k/d for turns in place. With 200 trials a variance estimate lies
  // within [0.73, 1.33] of the truth with probability 0.999 (χ², 199 dof).
  Scenario scenario = load_scenario(source_path("scenarios/square_tile.yaml"));
  const double k = scenario.encoder_noise.wheel_noise_m2_per_m;
  const double d = scenario.robot.nominal_geometry().wheel_separation_m;
  SimulatedCalibrationSettings settings;
  settings.trials = 200;
  const SimulatedCalibration c = calibrate_in_simulation(scenario, settings);
  std::cout << "[ figure ] calibrated " << c.model.describe() << "; from the encoder noise kR = " << k / 2
            << ", kθ = " << k / d << ", kD = " << 2 * k / (d * d) << "\n";
  const double low = chi_square_quantile(0.0005, 199) / 199, high = chi_square_quantile(0.9995, 199) / 199;
  EXPECT_GT(c.model.k_range_m2_per_m / (k / 2), low);
  EXPECT_LT(c.model.k_range_m2_per_m / (k / 2), high);
  EXPECT_GT(c.model.k_turn_rad2_per_rad / (k / d), low);
  EXPECT_LT(c.model.k_turn_rad2_per_rad / (k / d), high);
  EXPECT_GT(c.model.k_drift_rad2_per_m / (2 * k / (d * d)), low);
  EXPECT_LT(c.model.k_drift_rad2_per_m / (2 * k / (d * d)), high);
  // A robot built as its URDF says has no systematic error to speak of.
  EXPECT_NEAR(c.correction.distance_scale, 1.0, 1e-3);
  EXPECT_NEAR(c.correction.turn_scale, 1.0, 1e-3);
}

TEST(SimulatedCalibration, FindsASystematicAxleError) {
  // An axle 1% longer than nominal: the robot turns 1% less than its encoders say.
  Scenario scenario = load_scenario(source_path("scenarios/square_tile.yaml"));
  scenario.robot_errors.wheel_separation_scale = 1.01;
  scenario.encoder_noise.wheel_noise_m2_per_m = 0.0;
  SimulatedCalibrationSettings settings;
  settings.trials = 3;
  const SimulatedCalibration c = calibrate_in_simulation(scenario, settings);
  EXPECT_NEAR(c.correction.turn_scale, 1.0 / 1.01, 1e-3);
  EXPECT_NEAR(c.correction.distance_scale, 1.0, 1e-3);
}

TEST(Consistency, MeanFinalNeesOfTheGaussianOverFiftySeedsLiesInTheChiSquareBand) {
  // square_tile's Gaussian uses the model `driftlab calibrate` measured for it.
  // Under consistency the sum of N final NEES values is χ² with 3N degrees of
  // freedom: the mean lies in [χ²₀.₀₂₅(3N), χ²₀.₉₇₅(3N)]/N with probability 0.95.
  Scenario scenario = load_scenario(source_path("scenarios/square_tile.yaml"));
  std::vector<EstimatorConfig> gaussian_only;
  for (const auto& config : scenario.estimators) {
    if (config.type == &gaussian_estimator_type()) gaussian_only.push_back(config);
  }
  ASSERT_EQ(gaussian_only.size(), 1u);
  scenario.estimators = gaussian_only;
  scenario.expectations.clear();
  const int runs = 50;
  double sum = 0.0;
  for (int i = 0; i < runs; ++i) {
    scenario.seed = 1000 + static_cast<std::uint64_t>(i);
    sum += run_scenario(scenario).estimates[0].metrics.nees_final;
  }
  const double mean = sum / runs;
  const double low = chi_square_quantile(0.025, 3.0 * runs) / runs;
  const double high = chi_square_quantile(0.975, 3.0 * runs) / runs;
  std::cout << "[ figure ] mean final NEES over " << runs << " seeds: " << mean << ", 95% band [" << low << ", "
            << high << "]\n";
  EXPECT_GT(mean, low);
  EXPECT_LT(mean, high);
}

// Means over seeds 2000-2019 of an estimator of square_tile with the
// estimators' calibration and the same one told the correction may be off by
// 1% either way (systematic_prior), on a robot whose build has drifted from
// that calibration: its axle 1% longer (it turns 1% less than the correction
// says) and its wheels 0.5% larger.
struct OffCalibration {
  double plain_nees = 0.0, plain_in_95 = 0.0, carried_nees = 0.0, carried_in_95 = 0.0;
};

template <typename Settings>
OffCalibration off_calibration(const EstimatorType& type) {
  Scenario scenario = load_scenario(source_path("scenarios/square_tile.yaml"));
  scenario.robot_errors.wheel_separation_scale = 1.01;
  scenario.robot_errors.left_wheel_radius_scale = scenario.robot_errors.right_wheel_radius_scale = 1.005;
  EstimatorConfig plain;
  for (const auto& config : scenario.estimators) {
    if (config.type == &type) plain = config;
  }
  EXPECT_EQ(plain.type, &type);
  EstimatorConfig carried = plain;
  carried.name = "carried";
  Settings settings = *plain.template settings_as<Settings>();
  SystematicErrorPrior prior;
  prior.distance_scale_sigma = 0.01;
  prior.turn_scale_sigma = 0.01;
  settings.systematic_prior = prior;
  carried.settings = settings;
  scenario.estimators = {plain, carried};
  scenario.expectations.clear();
  const int runs = 20;
  OffCalibration out;
  for (int i = 0; i < runs; ++i) {
    scenario.seed = 2000 + static_cast<std::uint64_t>(i);
    const RunResult result = run_scenario(scenario);
    out.plain_nees += result.estimates[0].metrics.nees_mean / runs;
    out.plain_in_95 += result.estimates[0].metrics.in_95_ellipse_fraction / runs;
    out.carried_nees += result.estimates[1].metrics.nees_mean / runs;
    out.carried_in_95 += result.estimates[1].metrics.in_95_ellipse_fraction / runs;
  }
  std::cout << "[ figure ] a calibration 1% off, " << type.name << " over " << runs << " seeds: plain NEES mean " << out.plain_nees
            << ", inside its 95% ellipse " << 100.0 * out.plain_in_95 << "%; carrying it, " << out.carried_nees << " and "
            << 100.0 * out.carried_in_95 << "%\n";
  return out;
}

// The plain estimator's mean NEES above the 3-dof χ² band (9.35 at 97.5%)
// and its ellipse missing the truth most of the time; the one that carries
// the error inside the band, its ellipse holding the truth over 90% of the time.
void expect_plain_breaks_and_carried_holds(const OffCalibration& o) {
  EXPECT_GT(o.plain_nees, chi_square_quantile(0.975, 3.0));
  EXPECT_LT(o.plain_in_95, 0.6);
  EXPECT_GT(o.carried_nees, 0.5);
  EXPECT_LT(o.carried_nees, chi_square_quantile(0.975, 3.0));
  EXPECT_GT(o.carried_in_95, 0.9);
}

// The plain Gaussian pose, which believes the correction exact, grows
// overconfident lap after lap; the augmented one carries the error in its
// covariance and stays consistent. Measured: plain NEES mean 14.2, truth
// inside its 95% ellipse 34% of the time; augmented 2.35 and 96%. Seeded;
// each figure is a mean over 20 runs, far from its bound.
TEST(Consistency, ACalibrationThatIsOffBreaksThePlainGaussianPoseAndTheAugmentedOneCoversIt) {
  const OffCalibration g = off_calibration<GaussianTypeSettings>(gaussian_estimator_type());
  expect_plain_breaks_and_carried_holds(g);
}

// The same in the sampled pose: each sample draws its own systematic error
// and moves by it, so the set spreads as the augmented Gaussian's covariance
// grows. Measured: the Gaussian's figures to two digits (14.2; 2.35 and 96%).
TEST(Consistency, TheSampledPoseCarriesTheSameSystematicErrorAsASampleEach) {
  const OffCalibration s = off_calibration<SamplesTypeSettings>(samples_estimator_type());
  expect_plain_breaks_and_carried_holds(s);
}

}  // namespace
}  // namespace driftlab
