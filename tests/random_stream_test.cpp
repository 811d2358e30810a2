// SPDX-License-Identifier: Apache-2.0
#include "estimators/random_stream.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

TEST(RandomStream, SameSeedAndNameGiveTheSameDraws) {
  RandomStream a(42, "wheel_encoders"), b(42, "wheel_encoders");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(0.0, 1.0), b.normal(0.0, 1.0));
}

TEST(RandomStream, OtherSeedOrOtherNameGivesOtherDraws) {
  RandomStream base(42, "wheel_encoders"), other_seed(43, "wheel_encoders"), other_name(42, "sonar");
  int same_seed_matches = 0, same_name_matches = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = base.uniform01();
    same_seed_matches += x == other_seed.uniform01();
    same_name_matches += x == other_name.uniform01();
  }
  EXPECT_EQ(same_seed_matches, 0);
  EXPECT_EQ(same_name_matches, 0);
}

TEST(RandomStream, ADerivedStreamDependsOnTheSeedAndIndexAloneAndDiffersByIndex) {
  RandomStream parent(42, "estimator/mcl"), same(42, "estimator/mcl");
  for (int i = 0; i < 50; ++i) parent.uniform01();  // draws from the parent do not move its parts' streams
  RandomStream a = parent.derived(3), b = same.derived(3), other = parent.derived(4), base = same.derived(0);
  int other_matches = 0, parent_matches = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform01();
    ASSERT_EQ(x, b.uniform01());
    other_matches += x == other.uniform01();
    parent_matches += base.uniform01() == same.uniform01();
  }
  EXPECT_EQ(other_matches, 0);
  EXPECT_EQ(parent_matches, 0);  // part 0 is not the parent's own stream
}

TEST(RandomStream, NormalDrawsHaveTheRequestedMeanAndVariance) {
  // n = 200000 draws of N(1.5, 0.5²): the sample mean's standard error is
  // 0.5/√n = 0.0011 and the sample variance's is σ²·√(2/n) = 0.00079; the
  // bounds below are 5 standard errors (two-sided p < 6e-7), and the seed is fixed.
  RandomStream random(7, "normal_test");
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  std::vector<double> draws(n);
  for (double& x : draws) {
    x = random.normal(1.5, 0.5);
    sum += x;
  }
  const double mean = sum / n;
  for (const double x : draws) sum_sq += (x - mean) * (x - mean);
  const double variance = sum_sq / (n - 1);
  EXPECT_NEAR(mean, 1.5, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(variance, 0.25, 5 * 0.25 * std::sqrt(2.0 / n));
  // 68.3% within one sigma: binomial standard error √(p(1−p)/n) = 0.00104.
  int within = 0;
  for (const double x : draws) within += std::abs(x - 1.5) < 0.5;
  EXPECT_NEAR(static_cast<double>(within) / n, 0.682689, 5 * 0.00104);
}

TEST(RandomStream, UniformDrawsLieInTheUnitInterval) {
  RandomStream random(1, "uniform_test");
  double lowest = 1.0, highest = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = random.uniform01();
    lowest = std::min(lowest, u);
    highest = std::max(highest, u);
  }
  EXPECT_GE(lowest, 0.0);
  EXPECT_LT(highest, 1.0);
  EXPECT_LT(lowest, 1e-3);
  EXPECT_GT(highest, 1.0 - 1e-3);
}

}  // namespace
}  // namespace driftlab
