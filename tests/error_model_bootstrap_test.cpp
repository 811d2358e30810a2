// SPDX-License-Identifier: Apache-2.0
// The block bootstrap's intervals of the error model: as wide as the
// independent windows' own where the windows are independent, and wide
// enough where consecutive windows err together, which the intervals that
// assume independence are not.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/error_model_bootstrap.h"
#include "estimators/error_model_fit.h"

namespace driftlab {
namespace {

constexpr double kRange = 2.0e-6, kTurn = 1.0e-5, kDrift = 4.0e-5;

// n windows of 1 s in time order, straight (0.3 m) and turning in place
// (1 rad) by turns; each kind's normalized errors an AR(1) series with
// lag-1 correlation rho (0: independent), scaled to the model's variances.
std::vector<MotionWindow> windows(std::size_t n, double rho, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  const double innovation = std::sqrt(1.0 - rho * rho);
  double z_range = normal(random), z_straight_heading = normal(random), z_turn = normal(random);
  std::vector<MotionWindow> out;
  for (std::size_t i = 0; i < n; ++i) {
    MotionWindow w;
    w.start_t_s = static_cast<double>(i);
    w.end_t_s = w.start_t_s + 1.0;
    if (i % 2 == 0) {
      z_range = rho * z_range + innovation * normal(random);
      z_straight_heading = rho * z_straight_heading + innovation * normal(random);
      w.travelled_m = w.signed_travel_m = w.odometry_distance_m = 0.3;
      w.true_distance_m = 0.3 + z_range * std::sqrt(kRange * 0.3);
      w.true_turn_rad = z_straight_heading * std::sqrt(kDrift * 0.3);
    } else {
      z_turn = rho * z_turn + innovation * normal(random);
      w.turned_rad = 1.0;
      w.odometry_turn_rad = 1.0;
      w.true_turn_rad = 1.0 + z_turn * std::sqrt(kTurn * 1.0);
    }
    out.push_back(w);
  }
  return out;
}

// Independent windows: the bootstrap's interval of kR is about the χ² one
// (within a third either way), its centre about the value.
TEST(ErrorModelBootstrap, OnIndependentWindowsItsIntervalsAreTheAnalyticOnes) {
  const std::vector<MotionWindow> w = windows(2000, 0.0, 3);
  ErrorModelFit fit = fit_error_model(w);
  const FittedParameter analytic = fit.k_range_m2_per_m;
  const BlockBootstrap b = bootstrap_intervals(w, {}, &fit);
  EXPECT_TRUE(b.applied);
  EXPECT_EQ(b.block_windows, 13u);  // ceil(2000^(1/3))
  EXPECT_GE(b.replicates, 190);
  EXPECT_NEAR(b.range_lag1_correlation, 0.0, 0.1);  // 1000 independent residuals: σ of r about 0.03
  const double ratio = (fit.k_range_m2_per_m.high - fit.k_range_m2_per_m.low) / (analytic.high - analytic.low);
  std::printf("[ figure ] kR interval: bootstrap [%.4g, %.4g], chi-square [%.4g, %.4g]: width ratio %.3f\n",
              fit.k_range_m2_per_m.low, fit.k_range_m2_per_m.high, analytic.low, analytic.high, ratio);
  EXPECT_GT(ratio, 0.75);
  EXPECT_LT(ratio, 1.33);
  EXPECT_EQ(fit.k_range_m2_per_m.value, analytic.value);  // the value stays
}

// Windows that err together (lag-1 correlation 0.6): the χ² interval, which
// takes them as independent, misses the true kR far more often than its 5%
// (the variance of the sample variance is (1 + ρ²)/(1 − ρ²) = 2.1 times the
// independent one's); the bootstrap's misses it less often, though still
// more than 5% (a block bootstrap of 300 windows sees the dependence only
// within its blocks). Measured over 1000 such logs of 600 windows: the
// bootstrap covered kR in 90.2% of them, χ² in 84.5%. Over the 400 seeded
// logs here the bounds lie 2.5 standard errors (binomial, about 1.5-1.8
// points each; 1.3 for the paired difference) from those figures, a chance
// of about 1% that one fails.
TEST(ErrorModelBootstrap, WhereConsecutiveWindowsErrTogetherItCoversTheTrueValueAndIndependenceDoesNot) {
  int bootstrap_covers = 0, analytic_covers = 0;
  const int logs = 400;
  double correlation = 0.0;
  for (int seed = 1; seed <= logs; ++seed) {
    const std::vector<MotionWindow> w = windows(600, 0.6, static_cast<std::uint64_t>(seed));
    ErrorModelFit fit = fit_error_model(w);
    analytic_covers += fit.k_range_m2_per_m.low <= kRange && kRange <= fit.k_range_m2_per_m.high;
    const BlockBootstrap b = bootstrap_intervals(w, {}, &fit, {100, 0});
    correlation += b.range_lag1_correlation / logs;
    bootstrap_covers += fit.k_range_m2_per_m.low <= kRange && kRange <= fit.k_range_m2_per_m.high;
  }
  std::printf("[ figure ] lag-1 correlation 0.6: kR covered by the bootstrap in %d of %d logs, by the chi-square interval in %d; "
              "measured correlation %.3f\n", bootstrap_covers, logs, analytic_covers, correlation);
  EXPECT_NEAR(correlation, 0.6, 0.1);
  EXPECT_LE(analytic_covers, 356);   // 89%
  EXPECT_GE(bootstrap_covers, 346);  // 86.5%
  EXPECT_GE(bootstrap_covers - analytic_covers, 10);  // 2.5 points
}

}  // namespace
}  // namespace driftlab
