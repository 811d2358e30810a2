// SPDX-License-Identifier: Apache-2.0
#include "estimators/laser_weigher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimators/scanner_poses.h"

namespace driftlab {

LaserWeigher::LaserWeigher(const Map2D& map, const FreeSpace& free_space, const LaserGeometry& laser,
                           const LaserModelSettings& settings, const SampledPoseSettings& update_thresholds,
                           const std::optional<LaserBeamModelParameters>& test_sensor)
    : free_space_(free_space),
      likelihood_(map, laser, settings),
      laser_base_(laser.X_base_laser),
      update_distance_m_(update_thresholds.update_distance_m),
      update_angle_rad_(update_thresholds.update_angle_rad) {
  if (test_sensor) {
    if (settings.model != LaserModelSettings::Model::kLikelihoodField) {
      throw std::invalid_argument("laser weigher: the consistency test needs the likelihood field's moments");
    }
    LaserBeamModelParameters sensor = *test_sensor;
    sensor.range_max_m = laser.range_max_m;
    test_sensor_.emplace(sensor);
  }
}

double LaserWeigher::score_block(std::size_t b, const WeighingSet& set, const Pose2& X_sample_laser, TestSums* test) {
  const std::size_t first = b * kSampleBlock, end = set.block_end(b);
  const std::vector<Pose2>& poses = set.samples.poses();
  const std::vector<double>& weights = set.samples.weights();
  // The block's possible samples, by their place in it, from its first index on.
  std::uint32_t* const chosen = chosen_.data() + first;
  std::size_t count = 0;
  for (std::size_t i = first; i < end; ++i) {
    const Pose2& p = poses[i];
    // A sample inside a wall or outside the building is a pose the robot cannot have.
    if (weights[i] > 0.0 && free_space_.enclosed(free_space_.cell_of({p.x_m, p.y_m}))) {
      chosen[count++] = static_cast<std::uint32_t>(i - first);
    } else {
      log_likelihoods_[i] = -std::numeric_limits<double>::infinity();
    }
  }
  const ScannerPoseArrays at{scanner_x_m_.data() + first, scanner_y_m_.data() + first, scanner_cos_.data() + first,
                             scanner_sin_.data() + first};
  scanner_poses_of(poses.data() + first, chosen, count, X_sample_laser, at, simd_path_);
  double* const sums = sums_.data() + first;
  likelihood_.log_likelihoods({at.x_m, at.y_m, at.cos_theta, at.sin_theta, count}, sums);
  // log w + Σ log p, and the block's largest.
  double most = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = first + chosen[k];
    const double l = std::log(weights[i]) + sums[k];
    log_likelihoods_[i] = l;
    most = std::max(most, l);
  }
  if (test) {
    TestSums t;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = first + chosen[k];
      const double w = weights[i];
      const Pose2& p = poses[i];
      t.weight += w, t.score += w * sums[k];
      t.x += w * p.x_m, t.y += w * p.y_m, t.xx += w * p.x_m * p.x_m, t.yy += w * p.y_m * p.y_m;
      t.scanner_x += w * at.x_m[k], t.scanner_y += w * at.y_m[k];
      t.scanner_cos += w * at.cos_theta[k], t.scanner_sin += w * at.sin_theta[k];
    }
    *test = t;
  }
  return most;
}

WeighingSums LaserWeigher::test_sums(const std::vector<TestSums>& blocks) const {
  TestSums all;
  for (const TestSums& t : blocks) {
    all.weight += t.weight, all.score += t.score;
    all.x += t.x, all.y += t.y, all.xx += t.xx, all.yy += t.yy;
    all.scanner_x += t.scanner_x, all.scanner_y += t.scanner_y;
    all.scanner_cos += t.scanner_cos, all.scanner_sin += t.scanner_sin;
  }
  WeighingSums sums;
  if (!(all.weight > 0.0)) return sums;
  // The scan's expected score where the samples put the scanner on average
  // (a set the test judges is compact: MclSettings::recovery_spread_m).
  const double heading = std::atan2(all.scanner_sin, all.scanner_cos);
  const FieldScoreMoments expected =
      likelihood_.field_score_moments(all.scanner_x / all.weight, all.scanner_y / all.weight, std::cos(heading),
                                      std::sin(heading), *test_sensor_);
  sums.tested_weight = all.weight;
  sums.tested_deviation = all.score - all.weight * expected.mean;
  sums.tested_variance = all.weight * expected.variance;
  sums.tested_x = all.x, sums.tested_y = all.y, sums.tested_xx = all.xx, sums.tested_yy = all.yy;
  return sums;
}

void LaserWeigher::use_simd_path(SimdPath path) {
  likelihood_.use_simd_path(path);
  simd_path_ = path;
}

Weighing LaserWeigher::weigh_scan(const LaserScan& scan, const WeighingSet& set) {
  Weighing result;
  if (!likelihood_.set_scan(scan)) {
    result.outcome = Weighing::Outcome::kRejected;
    result.rejection = "rejected a laser scan whose beam count is not the laser's; later ones are counted";
    return result;
  }
  result.outcome = Weighing::Outcome::kSkipped;
  if (likelihood_.beams_used() == 0) return result;  // every beam at max range (the field scores none): no evidence
  if (weighed_at_) {
    const Pose2 moved = weighed_at_->between(set.odometry_now);
    if (std::hypot(moved.x_m, moved.y_m) < update_distance_m_ && std::abs(moved.theta_rad) < update_angle_rad_) {
      return result;
    }
  }
  weighed_at_ = set.odometry_now;
  const std::size_t n = set.samples.size();
  const Pose2 X_sample_laser = set.pending_motion.compose(laser_base_);
  auto& weights = set.samples.mutable_weights();
  log_likelihoods_.resize(n);
  for (std::vector<double>* scratch : {&scanner_x_m_, &scanner_y_m_, &scanner_cos_, &scanner_sin_, &sums_}) scratch->resize(n);
  chosen_.resize(n);
  const std::size_t blocks = set.blocks();
  block_partials_.resize(blocks);
  const bool testing = set.consistency_test && test_sensor_;
  block_tests_.assign(testing ? blocks : 0, TestSums{});
  set.parallel.run(blocks, [&](std::size_t b) {
    block_partials_[b] = score_block(b, set, X_sample_laser, testing ? &block_tests_[b] : nullptr);
  });
  if (testing) result.total = test_sums(block_tests_);
  double most = -std::numeric_limits<double>::infinity();
  for (const double m : block_partials_) most = std::max(most, m);
  if (std::isfinite(most)) {
    // Scaled by the largest, so that the best sample's weight is 1.
    set.parallel.run(blocks, [&](std::size_t b) {
      double sum = 0.0;
      for (std::size_t i = b * kSampleBlock, end = set.block_end(b); i < end; ++i) {
        const double w = std::exp(log_likelihoods_[i] - most);
        weights[i] = w;
        sum += w;
      }
      block_partials_[b] = sum;
    });
    for (const double sum : block_partials_) result.total.weight += sum;  // in block order: the same for any thread count
  }
  result.outcome = Weighing::Outcome::kWeighed;
  result.none_possible = !(result.total.weight > 0.0);
  // The scan's likelihood averaged over the set (Σ w·p, the weights being
  // normalized), per beam used: the augmented test's averages would
  // otherwise swing with the beam count.
  result.log_mean_likelihood = result.total.weight > 0.0
                                   ? (std::log(result.total.weight) + most) / static_cast<double>(likelihood_.beams_used())
                                   : 0.0;
  return result;
}

}  // namespace driftlab
