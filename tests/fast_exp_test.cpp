// SPDX-License-Identifier: Apache-2.0
#include "estimators/fast_exp.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"

namespace driftlab {
namespace {

// The distance between two finite doubles of one sign, in units in the last place.
std::int64_t ulps_apart(double a, double b) {
  std::int64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x > y ? x - y : y - x;
}

TEST(FastExp, IsWithinThreeUlpOfLibmOverItsRangeAndLibmsOutsideIt) {
  // Two million arguments uniform over [−708, 709], and a million over
  // [−1, 1] where the filter's mixtures mostly live. The largest error of
  // the series and the table's products is 3 ulp (it was 3 at the draws here).
  RandomStream random(1, "fast_exp");
  std::int64_t worst = 0;
  for (int i = 0; i < 3'000'000; ++i) {
    const double x = i < 2'000'000 ? -708.0 + 1417.0 * random.uniform01() : -1.0 + 2.0 * random.uniform01();
    worst = std::max(worst, ulps_apart(fast_exp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 3);
  // The ends of the range, and the exact values.
  EXPECT_EQ(fast_exp(0.0), 1.0);
  EXPECT_LE(ulps_apart(fast_exp(-708.0), std::exp(-708.0)), 3);
  EXPECT_LE(ulps_apart(fast_exp(709.0), std::exp(709.0)), 3);
  EXPECT_LE(ulps_apart(fast_exp(1.0), M_E), 1);
  // Beyond it libm answers: subnormals, 0, +∞ and NaN as std::exp gives them.
  EXPECT_EQ(fast_exp(-740.0), std::exp(-740.0));
  EXPECT_GT(fast_exp(-740.0), 0.0);
  EXPECT_EQ(fast_exp(-1e4), 0.0);
  EXPECT_EQ(fast_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(fast_exp(710.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(fast_exp(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace driftlab
