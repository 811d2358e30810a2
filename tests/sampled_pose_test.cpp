// SPDX-License-Identifier: Apache-2.0
// The sampled pose against the Gaussian pose and against itself: seeded, so
// the statistical bounds below (stated with their confidence) never flake.
#include "estimators/sampled_pose.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/normal_sampler.h"
#include "estimators/sine_table.h"

#include "estimators/gaussian_pose.h"
#include "estimators/random_stream.h"
#include "tests/covariance_soak.h"

namespace driftlab {
namespace {

// One motion of the odometry, for both representations.
std::vector<OdometryIncrement> straight(double metres, int steps) {
  return std::vector<OdometryIncrement>(steps, {metres / steps, 0.0, 0.0});
}
std::vector<OdometryIncrement> turn_in_place(double radians, int steps) {
  return std::vector<OdometryIncrement>(steps, {0.0, radians / steps, 0.0});
}
std::vector<OdometryIncrement> arc(double metres, double radians, int steps) {
  return std::vector<OdometryIncrement>(steps, {metres / steps, radians / steps, 0.0});
}
std::vector<OdometryIncrement> operator+(std::vector<OdometryIncrement> a, const std::vector<OdometryIncrement>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void run_samples(SampleSet& set, const std::vector<OdometryIncrement>& steps, const OdometryErrorModel& model,
                 RandomStream& random) {
  for (const OdometryIncrement& step : steps) {
    sample_motion(set, {step, std::abs(step.delta_s_m), std::abs(step.delta_theta_rad)}, model, random);
  }
}

GaussianPose run_gaussian(GaussianPose pose, const std::vector<OdometryIncrement>& steps,
                          const OdometryErrorModel& model) {
  for (const OdometryIncrement& step : steps) pose = propagate(pose, step, model);
  return pose;
}

TEST(SampledPose, RangeVarianceAfterTwoMetresIsTwiceThatAfterOne) {
  // n = 20,000 samples; the log of a ratio of two sample variances has standard
  // error √(2/(n−1) + 2/(n−1)) = 1.4%: the ±7% bound is 5 of them (p < 6e-7).
  const OdometryErrorModel range_only{1e-4, 0.0, 0.0};
  RandomStream random(1, "variances_add");
  SampleSet set(std::vector<Pose2>(20000));
  run_samples(set, straight(1.0, 1), range_only, random);
  const double after_one = set.covariance()(0, 0);
  run_samples(set, straight(1.0, 1), range_only, random);
  const double after_two = set.covariance()(0, 0);
  std::cout << "[ figure ] sampled range variance: 1 m " << after_one << " m², 2 m " << after_two
            << " m², ratio " << after_two / after_one << ", deviation ratio " << std::sqrt(after_two / after_one) << "\n";
  EXPECT_NEAR(after_two / after_one, 2.0, 2.0 * 0.07);
  EXPECT_NEAR(after_one, 1e-4, 1e-4 * 5 * std::sqrt(2.0 / 19999));  // var(s) = kR·s, 5 standard errors
}

// A bridged gap's covariance of (Δs, Δθ), correlated, drawn with the
// model's: with a zero model on a straight move from the origin at heading
// 0, each sample's x − Δs is its Δs error and θ its Δθ error. n = 40,000:
// a sample variance's standard error is √(2/n) = 0.71%, 4% is 5.6 of them;
// a correlation's is (1 − ρ²)/√n = 0.0042 at ρ = −0.5, and 0.025 is 6 of
// them (each p < 1e-7).
TEST(SampledPose, AnIncrementsAddedCovarianceIsDrawnWithItsCorrelation) {
  const IncrementVariance added{4e-4, 9e-4, -3e-4};  // ρ = −3e-4 / √(4e-4 · 9e-4) = −0.5
  RandomStream random(3, "added_covariance");
  SampleSet set(std::vector<Pose2>(40000));
  const OdometryIncrement step{0.5, 0.0, 0.0, added};
  sample_motion(set, {step, 0.5, 0.0}, OdometryErrorModel{0.0, 0.0, 0.0}, random);
  double ss = 0.0, tt = 0.0, st = 0.0, ms = 0.0, mt = 0.0;
  const double n = static_cast<double>(set.size());
  for (const Pose2& p : set.poses()) ms += (p.x_m - 0.5) / n, mt += p.theta_rad / n;
  for (const Pose2& p : set.poses()) {
    const double e_s = p.x_m - 0.5 - ms, e_t = p.theta_rad - mt;
    ss += e_s * e_s / (n - 1.0), tt += e_t * e_t / (n - 1.0), st += e_s * e_t / (n - 1.0);
  }
  std::printf("[ figure ] added covariance drawn: var Δs %.4g (4e-4), var Δθ %.4g (9e-4), ρ %.4f (-0.5)\n", ss, tt,
              st / std::sqrt(ss * tt));
  EXPECT_NEAR(ss / added.s_m2, 1.0, 0.04);
  EXPECT_NEAR(tt / added.theta_rad2, 1.0, 0.04);
  EXPECT_NEAR(st / std::sqrt(ss * tt), -0.5, 0.025);
  // Summed with the model's own: var Δs = kR·s + the added.
  SampleSet with_model(std::vector<Pose2>(40000));
  sample_motion(with_model, {step, 0.5, 0.0}, OdometryErrorModel{1e-3, 0.0, 0.0}, random);
  EXPECT_NEAR(with_model.covariance()(0, 0) / (1e-3 * 0.5 + added.s_m2), 1.0, 0.04);
}

// The estimator gathers the increments between moves of its set: their
// added covariances are summed into the move, and the estimate's covariance
// between moves holds them too (carried as the Gaussian pose does).
TEST(SampledPoseEstimator, AddedCovarianceGatheredBetweenMovesReachesTheSetAndTheEstimate) {
  SampledPoseSettings settings;
  settings.count = 20000;
  settings.update_distance_m = 1.0;  // four increments before the set moves
  SampledPoseEstimator estimator("s", DiffDriveGeometry{}, OdometryErrorModel{0.0, 0.0, 0.0}, {}, {}, settings,
                                 RandomStream(5, "gathered"));
  for (int k = 1; k <= 3; ++k) estimator.on_odometry(0.1 * k, {0.25, 0.0, 0.0, {1e-4, 0.0, 0.0}});
  EXPECT_NEAR(estimator.covariance_map()->coeff(0, 0), 3e-4, 1e-18);  // not yet moved: carried
  estimator.on_odometry(0.4, {0.25, 0.0, 0.0, {1e-4, 0.0, 0.0}});
  // Moved once by the four's sum, 4e-4; n = 20,000: 5 standard errors of a variance are 5%.
  EXPECT_NEAR(estimator.covariance_map()->coeff(0, 0) / 4e-4, 1.0, 0.05);
}

struct Path {
  const char* name;
  std::vector<OdometryIncrement> steps;
};

TEST(SampledPose, AgreesWithTheGaussianWhileTheHeadingSpreadIsSmall) {
  // 10,000 samples against Eq 4.19 along the same odometry. The sampling error
  // of a standard deviation is 1/√(2n) = 0.71%: 3% is 4.2 of them (p < 3e-5
  // per comparison), and the linearization error at these spreads is < 1%.
  const OdometryErrorModel model{1e-4, 1e-3, 2e-4};
  const std::vector<Path> paths = {
      {"straight 5 m", straight(5.0, 500)},
      {"90 degree turn", turn_in_place(M_PI / 2.0, 100)},
      {"arc", arc(2.0, M_PI / 2.0, 200)},
      {"1 m square", straight(1.0, 100) + turn_in_place(M_PI / 2, 50) + straight(1.0, 100) +
                         turn_in_place(M_PI / 2, 50) + straight(1.0, 100) + turn_in_place(M_PI / 2, 50) +
                         straight(1.0, 100) + turn_in_place(M_PI / 2, 50)},
  };
  for (const Path& path : paths) {
    RandomStream random(2, path.name);
    SampleSet set(std::vector<Pose2>(10000));
    run_samples(set, path.steps, model, random);
    const GaussianPose gaussian = run_gaussian({}, path.steps, model);
    const Eigen::Matrix3d sampled = set.covariance();
    const double heading_sd_deg = std::sqrt(gaussian.covariance(2, 2)) * 180.0 / M_PI;
    ASSERT_LT(heading_sd_deg, 10.0) << path.name;
    double worst = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double expected = std::sqrt(gaussian.covariance(axis, axis));
      if (expected < 1e-9) continue;  // e.g. no y spread on a pure turn
      worst = std::max(worst, std::abs(std::sqrt(sampled(axis, axis)) / expected - 1.0));
      EXPECT_NEAR(std::sqrt(sampled(axis, axis)) / expected, 1.0, 0.03)
          << path.name << ", axis " << axis << ", heading sd " << heading_sd_deg << " deg";
    }
    std::cout << "[ figure ] " << path.name << ": heading sd " << heading_sd_deg
              << " deg, largest gap between the samples' and Eq 4.19's standard deviations " << worst * 100.0 << " %\n";
  }
}

TEST(SampledPose, PartsFromTheGaussianAsTheHeadingSpreadGrows) {
  // Figure 4-1's banana: from a known position with heading spread σ, an
  // exact 1 m move. The Gaussian keeps var(y) = σ² and var(x) = 0; the samples
  // lie on the unit arc, var(y) = (1 − e^{−2σ²})/2 and x spreads too.
  const OdometryErrorModel exact{0.0, 0.0, 0.0};
  double last_gap = 0.0;
  for (const double sigma : {0.05, 0.2, 0.5, 1.0}) {
    RandomStream random(4, "banana");
    std::vector<Pose2> start;
    for (int i = 0; i < 10000; ++i) start.push_back({0.0, 0.0, random.normal(0.0, sigma)});
    SampleSet set(start);
    GaussianPose gaussian;
    gaussian.covariance(2, 2) = sigma * sigma;
    run_samples(set, straight(1.0, 1), exact, random);
    gaussian = run_gaussian(gaussian, straight(1.0, 1), exact);
    const double gap = 1.0 - std::sqrt(set.covariance()(1, 1) / gaussian.covariance(1, 1));
    std::cout << "[ figure ] heading sd " << sigma * 180.0 / M_PI << " deg: samples' y spread is " << gap * 100.0
              << " % below the Gaussian's, x spread " << std::sqrt(set.covariance()(0, 0)) << " m vs 0\n";
    EXPECT_NEAR(set.covariance()(1, 1), (1.0 - std::exp(-2.0 * sigma * sigma)) / 2.0,
                0.05 * (1.0 - std::exp(-2.0 * sigma * sigma)) / 2.0);
    EXPECT_GT(gap, last_gap - 0.01);
    last_gap = gap;
  }
  EXPECT_GT(last_gap, 0.3);
}

TEST(SampledPose, ExtendedMotionMovesAlongTheDirectionOffTheHeading) {
  // Eq 3-7 with α: a sample facing +y that moves 1 m at α = −90° goes to +x.
  SampleSet set({{0.0, 0.0, M_PI / 2.0}});
  RandomStream random(1, "alpha");
  sample_motion(set, {{1.0, 0.25, -M_PI / 2.0}, 1.0, 0.25}, OdometryErrorModel{}, random);
  EXPECT_NEAR(set.poses()[0].x_m, 1.0, 1e-15);
  EXPECT_NEAR(set.poses()[0].y_m, 0.0, 1e-15);
  EXPECT_NEAR(set.poses()[0].theta_rad, M_PI / 2.0 + 0.25, 1e-15);
  // And increment_between recovers α from two odometry poses.
  const OdometryIncrement step = increment_between({0, 0, M_PI / 2.0}, {1.0, 0.0, M_PI / 2.0 + 0.25});
  EXPECT_NEAR(step.delta_s_m, 1.0, 1e-15);
  EXPECT_NEAR(step.alpha_rad, -M_PI / 2.0, 1e-15);
  const OdometryIncrement backwards = increment_between({0, 0, 0}, {-1.0, 0.0, 0.0});
  EXPECT_NEAR(backwards.delta_s_m, -1.0, 1e-15);
  EXPECT_NEAR(backwards.alpha_rad, 0.0, 1e-15);
}

TEST(SampledPose, TheMotionsDirectionHasNoBiasAtAnyHeading) {
  // With no heading noise every sample moves straight along its heading:
  // the direction of its step is the heading, to trigonometry's precision.
  // Headings half a table step past an entry are where a nearest-entry
  // table pointed π/4096 = 0.77 mrad off, the same way for every sample.
  const OdometryErrorModel range_noise_only{1e-4, 0.0, 0.0};
  const double step = 2.0 * M_PI / SineTable::kSteps;
  double worst = 0.0;
  RandomStream random(3, "direction");
  for (int k = -2048; k < 2048; k += 7) {
    for (const double past : {0.0, 0.25, 0.4999, 0.5001}) {
      const double heading = (k + past) * step;
      SampleSet set(std::vector<Pose2>(8, Pose2{0.0, 0.0, heading}));
      sample_motion(set, {{0.1, 0.0, 0.0}, 0.1, 0.0}, range_noise_only, random);
      for (const Pose2& p : set.poses()) worst = std::max(worst, std::abs(wrap_angle(std::atan2(p.y_m, p.x_m) - heading)));
    }
  }
  EXPECT_LT(worst, 1e-12);
  // And the table's cos and sin are std::cos's and std::sin's to 5e-14 at any angle.
  double worst_value = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double angle = -20.0 + 40.0 * random.uniform01();
    double c, s;
    SineTable::instance().sincos(angle, &c, &s);
    worst_value = std::max({worst_value, std::abs(c - std::cos(angle)), std::abs(s - std::sin(angle))});
  }
  EXPECT_LT(worst_value, 5e-14);
}

TEST(SampledPose, BothNormalSamplersDrawTheMotionModelsSpread) {
  // 200,000 draws of one 1 m step with kR = 1e-2 (σ = 0.1 m): each sampler's
  // mean within 4 standard errors and its variance within 2% (about 4.5
  // standard errors of a sample variance); the table never goes past ±5σ.
  const OdometryErrorModel model{1e-2, 0.0, 0.0};
  for (const NormalSamplerKind kind : {NormalSamplerKind::kPolar, NormalSamplerKind::kTable}) {
    SampleSet set(std::vector<Pose2>(200000, Pose2{}));
    RandomStream random(5, "sampler");
    sample_motion(set, {{1.0, 0.0, 0.0}, 1.0, 0.0}, model, random, NormalSampler(kind));
    double sum = 0.0, sum_sq = 0.0, farthest = 0.0;
    for (const Pose2& p : set.poses()) sum += p.x_m, sum_sq += p.x_m * p.x_m, farthest = std::max(farthest, std::abs(p.x_m - 1.0));
    const double n = static_cast<double>(set.size()), mean = sum / n, variance = sum_sq / n - mean * mean;
    EXPECT_NEAR(mean, 1.0, 4.0 * 0.1 / std::sqrt(n));
    EXPECT_NEAR(variance, 0.01, 0.02 * 0.01);
    if (kind == NormalSamplerKind::kTable) {
      EXPECT_LE(farthest, 0.5 + 1e-12);
    }
  }
}

// The sampled estimate's covariance (SampleSet::covariance_about, which mcl
// reports too) over a million odometry updates of every kind: straight steps
// both ways, turns in place both ways, zero-length steps and arcs.
TEST(SampledPoseEstimator, AMillionUpdatesKeepTheCovarianceSymmetricAndPositiveSemiDefinite) {
  OdometryErrorModel model;
  model.k_range_m2_per_m = 1e-6;
  model.k_turn_rad2_per_rad = 6e-6;
  model.k_drift_rad2_per_m = 3.5e-5;
  SampledPoseSettings settings;
  settings.count = 200;
  SampledPoseEstimator estimator("samples", DiffDriveGeometry{}, model, OdometryCorrection{}, {0.0, 0.0, 0.0}, settings,
                                 RandomStream(9, "sampled_covariance_soak"));
  const testing::CovarianceSoakResult soak = testing::soak_covariance(
      1'000'000, RandomStream(9, "sampled_covariance_kinds"),
      [&](const OdometryIncrement& step, long n) { estimator.on_odometry(0.01 * static_cast<double>(n), step); },
      [&] { return *estimator.covariance_map(); });
  EXPECT_EQ(soak.checks, 1000);
  std::printf("[ figure ] 1M sampled updates: smallest eigenvalue over largest, worst %.3g\n", soak.worst_ratio);
}

// A start known to within a covariance: 20,000 samples drawn from it have
// its variances within 4% (the standard error of each is 1%: a 4σ bound,
// which a correct draw misses once in 16,000).
TEST(SampledPoseEstimator, ASpreadStartDrawsItsSamplesFromTheStartsCovariance) {
  SampledPoseSettings settings;
  settings.count = 20000;
  SampledPoseEstimator estimator("samples", DiffDriveGeometry{}, OdometryErrorModel{}, OdometryCorrection{},
                                 {1.0, -2.0, 3.0}, settings, RandomStream(4, "spread_start"));
  const Eigen::Matrix3d start = Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal();
  estimator.spread_start(start);
  const Eigen::Matrix3d c = *estimator.covariance_map();
  std::printf("[ figure ] spread start: variances over the start's %.4f %.4f %.4f\n", c(0, 0) / start(0, 0), c(1, 1) / start(1, 1), c(2, 2) / start(2, 2));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c(i, i) / start(i, i), 1.0, 0.04) << i;
  EXPECT_NEAR(c(0, 1) / std::sqrt(c(0, 0) * c(1, 1)), 0.0, 0.03);  // its standard error is 0.7%
  const Pose2 mean = estimator.pose_map_base();
  EXPECT_NEAR(mean.x_m, 1.0, 3.0 * 0.1 / std::sqrt(20000.0));
  EXPECT_NEAR(wrap_angle(mean.theta_rad - 3.0), 0.0, 3.0 * 0.05 / std::sqrt(20000.0));  // across ±π: the circular mean
  EXPECT_THROW(estimator.spread_start(Eigen::Matrix3d::Zero()), std::invalid_argument);
}

// Each sample's own systematic error (systematic_error_prior.h): with no
// random error in the model, a straight 5 m drive spreads the set along x
// only by ε_s·5 m, so its variance is σ_s²·25 m², and its heading by
// ε_δ·5 m. 20,000 samples: a sample variance's standard error is
// √(2/19999) = 1%, and the ±5% bounds are 5 of them (p < 6e-7).
TEST(SampledPoseEstimator, CarryingASystematicErrorSpreadsTheSetAsItsPriorSays) {
  SampledPoseSettings settings;
  settings.count = 20000;
  settings.update_distance_m = 0.0;  // the set moves at every reading
  SampledPoseEstimator estimator("samples", DiffDriveGeometry{}, OdometryErrorModel{}, OdometryCorrection{}, {0.0, 0.0, 0.0},
                                 settings, RandomStream(8, "systematic"));
  SystematicErrorPrior prior;
  prior.distance_scale_sigma = 0.01;
  prior.drift_sigma_rad_per_m = 0.002;
  estimator.carry_systematic_error(prior);
  for (int k = 1; k <= 100; ++k) estimator.on_odometry(0.01 * k, {0.05, 0.0, 0.0});
  const Eigen::Matrix3d c = *estimator.covariance_map();
  std::printf("[ figure ] carried systematic error over 5 m: var x %.4g (expected %.4g), var theta %.4g (expected %.4g)\n",
              c(0, 0), 0.01 * 0.01 * 25.0, c(2, 2), 0.002 * 0.002 * 25.0);
  EXPECT_NEAR(c(0, 0) / (0.01 * 0.01 * 25.0), 1.0, 0.05);
  EXPECT_NEAR(c(2, 2) / (0.002 * 0.002 * 25.0), 1.0, 0.05);
  EXPECT_NEAR(estimator.pose_map_base().x_m, 5.0, 5.0 * 0.05 / std::sqrt(20000.0));  // ε's mean is 0
}

}  // namespace
}  // namespace driftlab
