// SPDX-License-Identifier: Apache-2.0
#include "estimators/calibration.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "estimators/odometry_error_model.h"

namespace driftlab {
namespace {

TEST(Calibration, TheNotesTableGivesItsNormalizedMeasuresAndMean) {
  // §1.4.6: encoder 890, 1012, 1003 mm against measured 930, 1044, 1020 mm.
  const CalibrationResult r = calibrate({{0.890, 0.930}, {1.012, 1.044}, {1.003, 1.020}}, 1.0);
  ASSERT_EQ(r.normalized.size(), 3u);
  EXPECT_NEAR(r.normalized[0], 0.930 / 0.890, 1e-15);
  // The notes' figures, 1044.9, 1031.6, 1016.9 and a mean of 1031.1 mm, are these truncated to 0.1 mm.
  EXPECT_NEAR(r.normalized[0] * 1000.0, 1044.94, 0.005);
  EXPECT_NEAR(r.normalized[1] * 1000.0, 1031.62, 0.005);
  EXPECT_NEAR(r.normalized[2] * 1000.0, 1016.95, 0.005);
  EXPECT_NEAR(r.mean_normalized * 1000.0, 1031.17, 0.005);
  EXPECT_EQ(std::floor(r.mean_normalized * 10000.0) / 10.0, 1031.1);
  EXPECT_NEAR(r.systematic_scale, 1.03117, 1e-5);
  // Sample variance with divisor n − 1 (Eq 1-6).
  double sum_sq = 0.0;
  for (const double x : r.normalized) sum_sq += (x - r.mean_normalized) * (x - r.mean_normalized);
  EXPECT_NEAR(r.sample_variance, sum_sq / 2.0, 1e-18);
  EXPECT_NEAR(r.sample_variance * 1e6, 196.08, 0.01);  // mm²: a deviation of 14 mm over 1 m
  EXPECT_NEAR(r.variance_per_unit, r.sample_variance, 1e-18);
  EXPECT_LT(r.variance_per_unit_low, r.variance_per_unit);
  EXPECT_GT(r.variance_per_unit_high, 10.0 * r.variance_per_unit);  // three measurements say little
  // The scale's 95% interval from Student's t(2), not the normal 1.96: with
  // three measurements it reaches past 1.0. t(2)'s quantile has a closed form,
  // (2p − 1)/√(2p(1 − p)) = 4.3027 at p = 0.975, as the published tables give.
  const double t2 = 0.95 / std::sqrt(2.0 * 0.975 * 0.025);
  EXPECT_NEAR(t2, 4.3027, 5e-5);
  const double half_width = t2 * std::sqrt(r.sample_variance / 3.0);
  EXPECT_NEAR(r.systematic_scale_high - r.systematic_scale, half_width, 1e-12);
  EXPECT_NEAR(r.systematic_scale - r.systematic_scale_low, half_width, 1e-12);
  EXPECT_LT(r.systematic_scale_low, 1.0);
}

TEST(Calibration, NeedsTwoUsableMeasurements) {
  EXPECT_THROW(calibrate({{1.0, 1.0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(calibrate({{0.0, 1.0}, {1.0, 1.0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(calibrate({{1.0, NAN}, {1.0, 1.0}}, 1.0), std::invalid_argument);
}

TEST(OdometryErrorModel, ReportsTheSeedsUnits) {
  OdometryErrorModel model{2e-6, 1e-3, 4e-4};
  EXPECT_NEAR(model.k_range_mm2_per_m(), 2.0, 1e-12);
  EXPECT_NEAR(model.k_turn_deg2_per_deg(), 1e-3 * 180.0 / M_PI, 1e-15);
  EXPECT_NEAR(model.k_drift_deg2_per_m(), 4e-4 * (180.0 / M_PI) * (180.0 / M_PI), 1e-12);
  // Eq 1-8 uses the amounts moved and turned.
  EXPECT_NEAR(model.heading_variance_rad2(-2.0, -M_PI), 1e-3 * M_PI + 4e-4 * 2.0, 1e-15);
  EXPECT_NEAR(model.range_variance_m2(-3.0), 6e-6, 1e-18);
  EXPECT_EQ(model.validate(), "");
  const OdometryErrorModel negative{-1.0, 0, 0};
  EXPECT_NE(negative.validate().find("k_range_m2_per_m"), std::string::npos);
}

}  // namespace
}  // namespace driftlab
