// SPDX-License-Identifier: Apache-2.0
#include "estimators/sample_set.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

TEST(SampleSet, MeanHeadingIsCircularAcrossPi) {
  const SampleSet set({{0, 0, M_PI - 0.1}, {2, 0, -M_PI + 0.1}});
  const Pose2 m = set.mean();
  EXPECT_NEAR(m.x_m, 1.0, 1e-15);
  EXPECT_NEAR(std::abs(m.theta_rad), M_PI, 1e-12);
  // Deviations about it are ±0.1 rad, not ±(π − 0.1): var = (0.01 + 0.01)/(n − 1).
  EXPECT_NEAR(set.covariance()(2, 2), 0.02, 1e-12);
}

TEST(SampleSet, CovarianceOfEqualWeightsDividesByNMinusOne) {
  const SampleSet set({{1, 0, 0}, {2, 1, 0}, {3, 5, 0}});
  const Eigen::Matrix3d C = set.covariance();
  EXPECT_NEAR(C(0, 0), 1.0, 1e-12);                          // x: 1, 2, 3
  EXPECT_NEAR(C(1, 1), (4.0 + 1.0 + 9.0) / 2.0, 1e-12);      // y: 0, 1, 5 about 2
  EXPECT_NEAR(C(0, 1), ((-1.0) * (-2.0) + 0.0 + 1.0 * 3.0) / 2.0, 1e-12);
}

TEST(CumulativeTable, PicksTheEntryWhoseCumulativeWeightBracketsU) {
  // Eq 5-6: cumulative 0.25, 0.75, 1.0.
  const CumulativeTable table({1.0, 2.0, 1.0});
  EXPECT_EQ(table.pick(0.0), 0u);
  EXPECT_EQ(table.pick(0.2499), 0u);
  EXPECT_EQ(table.pick(0.25), 1u);
  EXPECT_EQ(table.pick(0.7499), 1u);
  EXPECT_EQ(table.pick(0.75), 2u);
  EXPECT_EQ(table.pick(0.999999), 2u);
  EXPECT_THROW(CumulativeTable({0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(CumulativeTable({1.0, -1.0}), std::invalid_argument);
}

TEST(SampleSet, ImportanceResamplingPicksInProportionToWeight) {
  // 4 poses weighted 0.1, 0.2, 0.3, 0.4; 100,000 picks. Pearson's χ² with 3
  // degrees of freedom stays under 16.27 with probability 0.999.
  std::vector<Pose2> poses;
  for (int i = 0; i < 4; ++i) poses.push_back({static_cast<double>(i), 0, 0});
  const std::vector<double> weights{0.1, 0.2, 0.3, 0.4};
  std::vector<Pose2> many;
  std::vector<double> many_weights;
  for (int k = 0; k < 25000; ++k) {
    for (int i = 0; i < 4; ++i) {
      many.push_back(poses[i]);
      many_weights.push_back(weights[i]);
    }
  }
  RandomStream random(3, "resample_test");
  const SampleSet resampled = SampleSet(many, many_weights).resample_importance(random);
  double counts[4] = {0, 0, 0, 0};
  for (const Pose2& p : resampled.poses()) counts[static_cast<int>(p.x_m)] += 1.0;
  double chi2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double expected = 100000.0 * weights[i];
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 16.27);
  EXPECT_NEAR(resampled.weights()[0], 1e-5, 1e-20);
}

TEST(SampleSet, SystematicResamplingCopiesEachSampleWithinOneOfNTimesItsWeight) {
  // The low-variance resampler's defining property, for any offset.
  const std::vector<double> weights{0.05, 0.4, 0.05, 0.3, 0.2};
  std::vector<Pose2> poses;
  for (int i = 0; i < 5; ++i) poses.push_back({static_cast<double>(i), 0, 0});
  for (int seed = 0; seed < 20; ++seed) {
    RandomStream random(seed, "systematic_test");
    std::vector<Pose2> ten;
    std::vector<double> ten_weights;
    for (int k = 0; k < 20; ++k) {
      ten.push_back(poses[k % 5]);
      ten_weights.push_back(weights[k % 5]);
    }
    const SampleSet resampled = SampleSet(ten, ten_weights).resample_systematic(random);
    ASSERT_EQ(resampled.size(), 20u);
    std::map<int, int> counts;
    for (const Pose2& p : resampled.poses()) ++counts[static_cast<int>(p.x_m)];
    for (int i = 0; i < 5; ++i) EXPECT_LE(std::abs(counts[i] - 20.0 * weights[i]), 4.0 + 1e-9) << i;
  }
}

TEST(SampleSet, EffectiveSampleSizeRunsFromOneToN) {
  SampleSet set(std::vector<Pose2>(10));
  EXPECT_NEAR(set.effective_sample_size(), 10.0, 1e-12);
  set.mutable_weights() = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(set.effective_sample_size(), 1.0, 1e-12);
  set.mutable_weights() = {3, 1, 0, 0, 0, 0, 0, 0, 0, 0};
  set.normalize();
  EXPECT_NEAR(set.weights()[0], 0.75, 1e-15);
  EXPECT_NEAR(set.effective_sample_size(), 1.0 / (0.75 * 0.75 + 0.25 * 0.25), 1e-12);
}

TEST(PickJoint, IndependentCoinsGiveEqualProportionsOfTheFourPairs) {
  // §3.2's coin tossing: 40,000 joint picks, each pair expected 10,000 times;
  // binomial standard deviation √(n·p·(1−p)) = 86.6, bound 5 of them.
  const ScalarSampleSet coin{{0.0, 1.0}, {0.5, 0.5}};
  RandomStream random(11, "coins");
  const auto joint = pick_joint(coin, coin, 40000, random);
  std::map<std::pair<double, double>, int> counts;
  for (const auto& pair : joint) ++counts[pair];
  ASSERT_EQ(counts.size(), 4u);
  for (const auto& [pair, count] : counts) EXPECT_NEAR(count, 10000, 5 * 86.6);
}

}  // namespace
}  // namespace driftlab
