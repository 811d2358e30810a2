// SPDX-License-Identifier: Apache-2.0
// Alignment, association and evo's APE and RPE, against values the
// geometry gives exactly.
#include "estimators/trajectory_alignment.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/ape_rpe.h"
#include "estimators/random_stream.h"
#include "estimators/trajectory_association.h"

namespace driftlab {
namespace {

// A wandering path of n poses.
std::vector<Pose2> random_path(RandomStream& random, std::size_t n) {
  std::vector<Pose2> path{{random.normal(0.0, 3.0), random.normal(0.0, 3.0), random.normal(0.0, 1.0)}};
  for (std::size_t i = 1; i < n; ++i) {
    path.push_back(path.back().compose({random.normal(0.3, 0.1), random.normal(0.0, 0.05), random.normal(0.0, 0.2)}));
  }
  return path;
}

TEST(TrajectoryAlignment, UmeyamaRecoversAKnownSimilarityExactly) {
  RandomStream random(7, "alignment");
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Pose2> estimate = random_path(random, 50);
    Similarity2 known;
    known.scale = 0.5 + random.uniform01() * 2.0;
    known.rotation_rad = (random.uniform01() * 2.0 - 1.0) * M_PI;
    known.translation_m = {random.normal(0.0, 10.0), random.normal(0.0, 10.0)};
    std::vector<Pose2> truth;
    for (const Pose2& p : estimate) truth.push_back(known.apply(p));
    const Similarity2 sim = align_trajectory(truth, estimate, TrajectoryAlignment::kSim2);
    EXPECT_NEAR(sim.scale, known.scale, 1e-12);
    EXPECT_NEAR(wrap_angle(sim.rotation_rad - known.rotation_rad), 0.0, 1e-12);
    EXPECT_NEAR((sim.translation_m - known.translation_m).norm(), 0.0, 1e-9);
    // Rigid: a truth made by a rigid transform is recovered by SE(2) too, with scale 1.
    known.scale = 1.0;
    truth.clear();
    for (const Pose2& p : estimate) truth.push_back(known.apply(p));
    const Similarity2 rigid = align_trajectory(truth, estimate, TrajectoryAlignment::kSe2);
    EXPECT_EQ(rigid.scale, 1.0);
    EXPECT_NEAR(wrap_angle(rigid.rotation_rad - known.rotation_rad), 0.0, 1e-12);
    EXPECT_NEAR((rigid.translation_m - known.translation_m).norm(), 0.0, 1e-9);
    const PoseErrors ape = absolute_pose_errors(truth, [&] {
      std::vector<Pose2> aligned;
      for (const Pose2& p : estimate) aligned.push_back(rigid.apply(p));
      return aligned;
    }());
    EXPECT_LT(error_statistics(ape.translation_m).max, 1e-9);
    EXPECT_LT(error_statistics(ape.rotation_rad).max, 1e-12);
  }
}

// With noise the answer is the least-squares one: any small change of the
// transform raises the sum of squared residuals.
TEST(TrajectoryAlignment, UmeyamaIsTheLeastSquaresTransformUnderNoise) {
  RandomStream random(11, "alignment");
  const std::vector<Pose2> estimate = random_path(random, 80);
  std::vector<Eigen::Vector2d> from, to;
  for (const Pose2& p : estimate) {
    from.emplace_back(p.x_m, p.y_m);
    to.emplace_back(2.0 + 0.9 * p.x_m - 0.3 * p.y_m + random.normal(0.0, 0.2), -1.0 + 0.3 * p.x_m + 0.9 * p.y_m + random.normal(0.0, 0.2));
  }
  const auto residual = [&](const Similarity2& s) {
    double sum = 0.0;
    for (std::size_t i = 0; i < from.size(); ++i) sum += (to[i] - s.apply(from[i])).squaredNorm();
    return sum;
  };
  for (const bool with_scale : {false, true}) {
    const Similarity2 best = umeyama_alignment(from, to, with_scale);
    const double least = residual(best);
    for (int k = 0; k < 4; ++k) {
      for (const double step : {-1e-4, 1e-4}) {
        Similarity2 moved = best;
        if (k == 0) moved.rotation_rad += step;
        if (k == 1) moved.translation_m.x() += step;
        if (k == 2) moved.translation_m.y() += step;
        if (k == 3 && with_scale) moved.scale += step;
        if (k == 3 && !with_scale) continue;
        EXPECT_GT(residual(moved), least) << "parameter " << k << " step " << step << " with_scale " << with_scale;
      }
    }
  }
}

TEST(TrajectoryAlignment, AMirroredPatternGetsARotationNotAReflection) {
  // `to` is `from` mirrored in the x axis: the best proper rotation, not the mirror.
  const std::vector<Eigen::Vector2d> from = {{1, 0}, {0, 1}, {-1, 0}, {0, -2}};
  std::vector<Eigen::Vector2d> to;
  for (const auto& p : from) to.emplace_back(p.x(), -p.y());
  const Similarity2 s = umeyama_alignment(from, to, true);
  EXPECT_TRUE(std::isfinite(s.rotation_rad));
  EXPECT_GT(s.scale, 0.0);
  EXPECT_THROW(umeyama_alignment({{1, 1}, {1, 1}}, {{0, 0}, {1, 0}}, false), std::invalid_argument);
  EXPECT_THROW(umeyama_alignment({{1, 1}}, {{0, 0}}, false), std::invalid_argument);
}

TEST(TrajectoryAlignment, OriginPutsTheFirstEstimateOnTheFirstTruth) {
  const std::vector<Pose2> truth = {{1.0, 2.0, 0.5}, {2.0, 2.0, 0.5}};
  const std::vector<Pose2> estimate = {{-3.0, 0.0, -1.0}, {-2.5, 0.0, -1.0}};
  const Similarity2 origin = align_trajectory(truth, estimate, TrajectoryAlignment::kOrigin);
  const Pose2 first = origin.apply(estimate[0]);
  EXPECT_NEAR(first.x_m, 1.0, 1e-12);
  EXPECT_NEAR(first.y_m, 2.0, 1e-12);
  EXPECT_NEAR(first.theta_rad, 0.5, 1e-12);
  // The covariance turns with the estimate: a variance along x becomes one along the turned axis.
  const Eigen::Matrix3d along_x = Eigen::Vector3d(1.0, 0.0, 0.25).asDiagonal();
  const Eigen::Matrix3d turned = origin.apply_covariance(along_x);
  const double c = std::cos(origin.rotation_rad), s = std::sin(origin.rotation_rad);
  EXPECT_NEAR(turned(0, 0), c * c, 1e-12);
  EXPECT_NEAR(turned(1, 1), s * s, 1e-12);
  EXPECT_NEAR(turned(0, 1), c * s, 1e-12);
  EXPECT_EQ(turned(2, 2), 0.25);
}

TEST(StampMatching, TheShorterTrajectorysStampsFindTheNearestWithinTheBound) {
  const std::vector<double> truth = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  // The estimate is shorter: each of its stamps finds the nearest true one, ties to the earlier.
  const std::vector<double> estimate = {0.049, 0.15, 0.31, 0.9};
  StampMatches m = match_nearest_stamps(truth, estimate, 0.02);
  EXPECT_EQ(m.estimate, (std::vector<std::size_t>{2}));
  EXPECT_EQ(m.truth, (std::vector<std::size_t>{3}));
  m = match_nearest_stamps(truth, estimate, 0.06);
  EXPECT_EQ(m.estimate, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(m.truth, (std::vector<std::size_t>{0, 1, 3}));  // 0.15 lies as near 0.1 as 0.2: the earlier
  // An offset shifts the estimate's clock: 0.9 − 0.4 matches 0.5.
  m = match_nearest_stamps(truth, estimate, 0.011, -0.4);
  EXPECT_EQ(m.estimate, (std::vector<std::size_t>{3}));
  EXPECT_EQ(m.truth, (std::vector<std::size_t>{5}));
  // The truth is the shorter: its stamps look for the estimate's.
  m = match_nearest_stamps({0.1, 0.5}, {0.0, 0.09, 0.12, 0.3, 0.52}, 0.05);
  EXPECT_EQ(m.truth, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(m.estimate, (std::vector<std::size_t>{1, 4}));
  EXPECT_TRUE(match_nearest_stamps({}, {1.0}, 1.0).truth.empty());
}

TEST(ApeRpe, StatisticsAreNumpysAndThePairsAreEvosOnTheTruth) {
  const ErrorStatistics s = error_statistics({3.0, 1.0, 2.0, 6.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  EXPECT_DOUBLE_EQ(s.sse, 50.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(3.5));  // divisor n: ((0 + 4 + 1 + 9) / 4)
  EXPECT_EQ(error_statistics({}).count, 0u);
  // A straight path, 0.4 m a pose.
  std::vector<Pose2> truth;
  for (int i = 0; i < 8; ++i) truth.push_back({0.4 * i, 0.0, 0.0});
  using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(rpe_pairs(truth, 3, RpeDelta::kFrames), (Pairs{{0, 3}, {3, 6}}));
  // By metres: picked where the path since the last pick first reaches 1 m (0.4 · 3 = 1.2).
  EXPECT_EQ(rpe_pairs(truth, 1.0, RpeDelta::kMetres), (Pairs{{3, 6}}));
  EXPECT_THROW(rpe_pairs(truth, 0.0, RpeDelta::kMetres), std::invalid_argument);
  EXPECT_THROW(rpe_pairs(truth, 1.5, RpeDelta::kFrames), std::invalid_argument);
  // An estimate that drifts 0.1 m sideways a pose and turns 0.01 rad: each
  // one-frame relative error is that motion's own error.
  std::vector<Pose2> estimate{truth[0]};
  for (int i = 1; i < 8; ++i) estimate.push_back(estimate.back().compose({0.4, 0.1, 0.01}));
  const PoseErrors rpe = relative_pose_errors(truth, estimate, rpe_pairs(truth, 1, RpeDelta::kFrames));
  ASSERT_EQ(rpe.translation_m.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) {
    EXPECT_NEAR(rpe.translation_m[k], 0.1, 1e-12);
    EXPECT_NEAR(rpe.rotation_rad[k], 0.01, 1e-12);
  }
  const PoseErrors ape = absolute_pose_errors(truth, estimate);
  EXPECT_EQ(ape.translation_m[0], 0.0);
  EXPECT_NEAR(ape.rotation_rad[7], 0.07, 1e-12);
}

}  // namespace
}  // namespace driftlab
