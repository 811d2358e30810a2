// SPDX-License-Identifier: Apache-2.0
#include "estimators/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

TEST(NormalDistribution, QuantileInvertsTheCdf) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167813, 1e-12);
  for (double p = 1e-6; p < 1.0; p += 0.0137) EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-14 + 1e-12 * p);
  EXPECT_NEAR(normal_cdf(1.0), 0.8413447460685429, 1e-15);
}

TEST(ChiSquareDistribution, TwoDegreesOfFreedomIsExponential) {
  for (const double x : {0.1, 1.0, 5.991464547107979, 20.0}) {
    EXPECT_NEAR(chi_square_cdf(x, 2.0), 1.0 - std::exp(-x / 2.0), 1e-14);
  }
  EXPECT_NEAR(chi_square_quantile(0.95, 2.0), -2.0 * std::log(0.05), 1e-9);
}

TEST(ChiSquareDistribution, TheNeesBandForFiftyRunsOfThreeDegrees) {
  // Two-sided 95% band of the mean NEES of N = 50 runs: χ²(150) quantiles / 50.
  const double low = chi_square_quantile(0.025, 150.0) / 50.0;
  const double high = chi_square_quantile(0.975, 150.0) / 50.0;
  EXPECT_NEAR(low, 2.36, 0.005);
  EXPECT_NEAR(high, 3.72, 0.005);
  EXPECT_NEAR(chi_square_cdf(chi_square_quantile(0.3, 7.5), 7.5), 0.3, 1e-10);
}

TEST(StudentTDistribution, OneAndTwoDegreesOfFreedomMatchTheirClosedForms) {
  for (const double t : {-30.0, -2.0, -0.3, 0.0, 0.7, 4.0, 100.0}) {
    EXPECT_NEAR(student_t_cdf(t, 1.0), 0.5 + std::atan(t) / M_PI, 1e-13);  // Cauchy
    EXPECT_NEAR(student_t_cdf(t, 2.0), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-13);
    EXPECT_NEAR(student_t_cdf(t, 4.0), 0.5 + t / (2.0 * std::sqrt(t * t + 4.0)) * (1.0 + 2.0 / (t * t + 4.0)), 1e-13);
  }
  EXPECT_NEAR(student_t_quantile(0.975, 1.0), std::tan(M_PI * 0.475), 1e-9);
}

TEST(StudentTDistribution, QuantilesOfTheTablesAndTheNormalLimit) {
  EXPECT_NEAR(student_t_quantile(0.975, 10.0), 2.228138851986, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30.0), 2.042272456301, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.995, 5.0), 4.032142983557, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.025, 7.0), -2.364624251593, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), normal_quantile(0.975), 1e-6);
  EXPECT_NEAR(student_t_cdf(student_t_quantile(0.3, 3.5), 3.5), 0.3, 1e-11);
}

// Binomial(10, 1/2): P(K ≤ 3) = (1 + 10 + 45 + 120) / 1024 exactly; the
// inverse gives back the p of a cdf, at either end.
TEST(BinomialDistribution, TheCdfCountsAndItsInverseFindsThePAgain) {
  EXPECT_NEAR(binomial_cdf(3, 10, 0.5), 176.0 / 1024.0, 1e-15);
  EXPECT_EQ(binomial_cdf(10, 10, 0.3), 1.0);
  EXPECT_EQ(binomial_cdf(0, 10, 0.0), 1.0);
  EXPECT_EQ(binomial_cdf(9, 10, 1.0), 0.0);
  EXPECT_NEAR(binomial_cdf(0, 20, 0.1), std::pow(0.9, 20), 1e-15);
  for (const double p : {0.5, 0.6867, 0.9}) EXPECT_NEAR(binomial_p_at_cdf(15, 20, binomial_cdf(15, 20, p)), p, 1e-12) << p;
  EXPECT_NEAR(binomial_p_at_cdf(0, 20, 0.5), 1.0 - std::pow(0.5, 1.0 / 20.0), 1e-12);  // (1 − p)^20 = 0.5
  EXPECT_EQ(binomial_p_at_cdf(20, 20, 0.8), 1.0);
}

}  // namespace
}  // namespace driftlab
