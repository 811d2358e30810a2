// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/wheel_encoders.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <iostream>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

TEST(WheelEncoders, CountsAreWholeTicksOfTheTrueAngleRoundedDown) {
  // 100 ticks per revolution: one tick every 3.6°.
  WheelEncoders encoders(100.0, 0.1, {}, RandomStream(1, "encoders"));
  const double tick_rad = 2.0 * M_PI / 100.0;
  EncoderReading r = encoders.sample(0.0, 0.0, 0.0);
  EXPECT_EQ(r.left_ticks, 0);
  r = encoders.sample(0.01, 50.5 * tick_rad, 0.999 * tick_rad);
  EXPECT_EQ(r.left_ticks, 50);
  EXPECT_EQ(r.right_ticks, 0);
  r = encoders.sample(0.02, -0.2 * tick_rad, 1.001 * tick_rad);
  EXPECT_EQ(r.left_ticks, -1);  // backwards past zero
  EXPECT_EQ(r.right_ticks, 1);
  EXPECT_DOUBLE_EQ(r.t_s, 0.02);
}

TEST(WheelEncoders, NoiseVarianceGrowsWithDistanceRolled) {
  // k = 1e-4 m²/m, one metre rolled in 100 samples: the reported distance has
  // variance k·1 m = 1e-4 m². Over 2000 independent runs the sample variance
  // lies within ±15% of it with probability 1 − 2e-11 (chi-square, 1999 dof:
  // standard error √(2/1999) = 3.2%, 15% is 4.7 standard errors).
  const double k = 1e-4, radius = 0.1, ticks_per_rev = 100000.0;
  const double metres_per_tick = 2.0 * M_PI * radius / ticks_per_rev;
  const int runs = 2000;
  double sum = 0.0, sum_sq = 0.0;
  for (int run = 0; run < runs; ++run) {
    WheelEncoders encoders(ticks_per_rev, radius, {k}, RandomStream(run, "encoders"));
    EncoderReading r = encoders.sample(0.0, 0.0, 0.0);
    for (int i = 1; i <= 100; ++i) r = encoders.sample(0.01 * i, 0.01 * i / radius, 0.0);
    const double error_m = r.left_ticks * metres_per_tick - 1.0;
    sum += error_m;
    sum_sq += error_m * error_m;
    ASSERT_EQ(r.right_ticks, 0);  // a wheel that does not turn reports no noise
  }
  const double mean = sum / runs;
  const double variance = (sum_sq - runs * mean * mean) / (runs - 1);
  std::cout << "[ figure ] encoder noise: variance " << variance << " m² over 1 m, expected " << k << "\n";
  EXPECT_NEAR(variance, k * 1.0, 0.15 * k);
  EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(k / runs) + metres_per_tick);  // 5 standard errors
}

TEST(WheelEncoders, SameSeedGivesTheSameTicks) {
  WheelEncoders a(76600.0, 0.0975, {1e-5}, RandomStream(9, "wheel_encoders"));
  WheelEncoders b(76600.0, 0.0975, {1e-5}, RandomStream(9, "wheel_encoders"));
  for (int i = 0; i < 500; ++i) {
    const EncoderReading ra = a.sample(0.01 * i, 0.05 * i, -0.03 * i);
    const EncoderReading rb = b.sample(0.01 * i, 0.05 * i, -0.03 * i);
    ASSERT_EQ(ra.left_ticks, rb.left_ticks);
    ASSERT_EQ(ra.right_ticks, rb.right_ticks);
  }
}

TEST(WheelEncoders, ACountPastWhatADoubleHoldsExactlyOrANanAngleIsAnErrorNotAWrappedCount) {
  // 1e9 ticks a turn (the URDF's bound) counts exactly to 2^52 ticks, 4.5
  // million turns: one past it is refused, as is the NaN of a diverged
  // physics step; up to it the count is exact.
  const double ticks_per_rev = 1e9, per_rad = ticks_per_rev / (2.0 * M_PI);
  WheelEncoders exact(ticks_per_rev, 0.1, {0.0}, RandomStream(1, "e"));
  const double last_exact_rad = 4503599627370496.0 / per_rad * (1.0 - 1e-12);
  EXPECT_EQ(exact.sample(1.0, last_exact_rad, 0.0).left_ticks,
            static_cast<std::int64_t>(std::floor(last_exact_rad * per_rad)));
  WheelEncoders past(ticks_per_rev, 0.1, {0.0}, RandomStream(1, "e"));
  EXPECT_THROW(past.sample(1.0, 0.0, 4503599627370496.0 / per_rad * (1.0 + 1e-9)), std::runtime_error);
  WheelEncoders diverged(ticks_per_rev, 0.1, {0.0}, RandomStream(1, "e"));
  EXPECT_THROW(diverged.sample(1.0, std::nan(""), 0.0), std::runtime_error);
}

}  // namespace
}  // namespace driftlab
