// SPDX-License-Identifier: Apache-2.0
#include "estimators/sample_summary.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "estimators/mean_difference.h"
#include "estimators/random_stream.h"

namespace driftlab {
namespace {

TEST(Percentile, InterpolatesBetweenClosestRanksLikeRAndNumPy) {
  const std::vector<double> one_to_ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(percentile(one_to_ten, 0.05), 1.45);
  EXPECT_DOUBLE_EQ(percentile(one_to_ten, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(percentile(one_to_ten, 0.95), 9.55);
  EXPECT_DOUBLE_EQ(percentile(one_to_ten, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(one_to_ten, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile({3.0}, 0.95), 3.0);
}

TEST(SampleSummary, MeanSpreadAndTheStudentIntervalOfEightValues) {
  // Unsorted on purpose, with a NaN and an infinity that must be left out.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SampleSummary s = summarize({9, 4, nan, 2, 5, 4, 7, 4, std::numeric_limits<double>::infinity(), 5});
  EXPECT_EQ(s.count, 8u);
  EXPECT_EQ(s.non_finite, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.standard_deviation, std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  const double half = 2.364624251593 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);  // t(0.975, 7)
  EXPECT_NEAR(s.mean_low, 5.0 - half, 1e-11);
  EXPECT_NEAR(s.mean_high, 5.0 + half, 1e-11);
}

TEST(SampleSummary, OneValueHasNoSpreadAndNoneHasNothing) {
  const SampleSummary one = summarize({0.25});
  EXPECT_DOUBLE_EQ(one.mean, 0.25);
  EXPECT_DOUBLE_EQ(one.median, 0.25);
  EXPECT_TRUE(std::isnan(one.standard_deviation));
  EXPECT_TRUE(std::isnan(one.mean_low));
  const SampleSummary none = summarize({std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(SampleSummary, TheMeansIntervalCoversTheTrueMeanNinetyFivePercentOfTheTime) {
  // 2000 samples of 10 normal values: coverage ~ Binomial(2000, 0.95), whose
  // 99.9% range is 0.95 ± 3.29·0.00487 = [0.934, 0.966].
  RandomStream random(7, "coverage");
  int covered = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> values;
    for (int i = 0; i < 10; ++i) values.push_back(random.normal(3.0, 0.5));
    const SampleSummary s = summarize(values);
    covered += s.mean_low <= 3.0 && 3.0 <= s.mean_high;
  }
  std::printf("[ figure ] %d of 2000 t intervals covered the mean\n", covered);
  EXPECT_GE(covered, 1868);
  EXPECT_LE(covered, 1932);
}

TEST(WilsonInterval, MatchesItsFormulaAndKeepsTheEndsOfAllOrNothing) {
  const Proportion p = wilson_interval(49, 50);
  EXPECT_DOUBLE_EQ(p.rate, 0.98);
  EXPECT_NEAR(p.low, 0.8950455641036219, 1e-12);
  EXPECT_NEAR(p.high, 0.9964607407283539, 1e-12);
  const Proportion none = wilson_interval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775327998628892, 1e-12);
  const Proportion all = wilson_interval(20, 20);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_LT(all.low, 1.0);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).rate));
}

// Holm's step-down: sorted, 0.01 · 4, max(0.04, 0.02 · 3), 0.03 · 2, then 0.5,
// each the running maximum, in the family's own order.
TEST(MeanDifference, HolmAdjustsAFamilyStepDown) {
  const std::vector<double> adjusted = holm_adjusted({0.03, 0.01, 0.5, 0.02});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_DOUBLE_EQ(adjusted[1], 0.04);
  EXPECT_DOUBLE_EQ(adjusted[3], 0.06);
  EXPECT_DOUBLE_EQ(adjusted[0], 0.06);
  EXPECT_DOUBLE_EQ(adjusted[2], 0.5);
  EXPECT_DOUBLE_EQ(holm_adjusted({0.6, 0.9})[0], 1.0);  // 1.2, at most 1
  EXPECT_DOUBLE_EQ(holm_adjusted({0.6, 0.9})[1], 1.0);  // the running maximum
  EXPECT_TRUE(holm_adjusted({}).empty());
}

TEST(MeanDifference, PairedTestOfThreePairsMatchesTheTwoDegreeClosedForm) {
  // Changes 1, 2, 6: mean 3, s = √7, t = 3/(√7/√3), two degrees of freedom.
  const MeanDifference d = paired_mean_difference({10, 20, 30}, {11, 22, 36});
  EXPECT_TRUE(d.paired);
  EXPECT_DOUBLE_EQ(d.difference, 3.0);
  EXPECT_DOUBLE_EQ(d.degrees_of_freedom, 2.0);
  const double t = 3.0 / (std::sqrt(7.0) / std::sqrt(3.0));
  EXPECT_NEAR(d.p_value, 1.0 - t / std::sqrt(2.0 + t * t), 1e-12);
  const double t_crit = 4.302652729696;  // t(0.975, 2)
  EXPECT_NEAR(d.low, 3.0 - t_crit * std::sqrt(7.0 / 3.0), 1e-9);
}

TEST(MeanDifference, IdenticalRunsShowNoChangeAndAConstantShiftIsCertain) {
  const MeanDifference same = paired_mean_difference({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(same.difference, 0.0);
  EXPECT_EQ(same.p_value, 1.0);
  const MeanDifference shifted = paired_mean_difference({1, 2, 3}, {1.5, 2.5, 3.5});
  EXPECT_EQ(shifted.p_value, 0.0);
  EXPECT_THROW(paired_mean_difference({1, 2}, {1}), std::invalid_argument);
}

TEST(MeanDifference, WelchWithEqualSpreadsHasTheTwoSampleDegreesOfFreedom) {
  // Equal sizes and variances: ν = 2(n − 1) = 4; t = 3/√(2/3).
  const MeanDifference d = welch_mean_difference({1, 2, 3}, {4, 5, 6});
  EXPECT_FALSE(d.paired);
  EXPECT_DOUBLE_EQ(d.difference, 3.0);
  EXPECT_NEAR(d.degrees_of_freedom, 4.0, 1e-12);
  const double t = 3.0 / std::sqrt(2.0 / 3.0);
  const double cdf = 0.5 + t / (2.0 * std::sqrt(t * t + 4.0)) * (1.0 + 2.0 / (t * t + 4.0));
  EXPECT_NEAR(d.p_value, 2.0 * (1.0 - cdf), 1e-12);
}

}  // namespace
}  // namespace driftlab
