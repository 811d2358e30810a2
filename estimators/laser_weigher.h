// SPDX-License-Identifier: Apache-2.0
// The laser's sensor update (Eq 5-3/5-4 with the laser's likelihood,
// laser_likelihood.h): each sample's weight w times p, as
// exp(log w + Σ log p − the set's largest of those), so that sums of
// hundreds of nats never underflow the lot. As AMCL, a scan is weighed only
// once the odometry has moved update_distance_m or turned update_angle_rad
// since the last one weighed: a standing robot's scans are not independent
// evidence. A sample inside a wall or outside the building gets weight zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "estimators/free_space.h"
#include "estimators/laser_likelihood.h"
#include "estimators/map2d.h"
#include "estimators/mcl_settings.h"
#include "estimators/sample_weigher.h"

namespace driftlab {

class LaserWeigher final : public SampleWeigher {
 public:
  // `laser` must be present. `free_space` must outlive the weigher (the filter owns both).
  // With `test_sensor`, a weighed scan also gives the consistency test its
  // sums (WeighingSet::consistency_test): Σw·(Σ log p − its mean) over the
  // possible samples, the mean and variance being the field's own moments
  // (laser_field_moments.h) at the samples' mean scanner pose, ranges read
  // as `test_sensor` says (its range_max is the laser's).
  LaserWeigher(const Map2D& map, const FreeSpace& free_space, const LaserGeometry& laser,
               const LaserModelSettings& settings, const SampledPoseSettings& update_thresholds,
               const std::optional<LaserBeamModelParameters>& test_sensor = std::nullopt);

  Weighing weigh_scan(const LaserScan& scan, const WeighingSet& set) override;
  // The vector path of the scanner's poses and the field's batch
  // (std::invalid_argument for one this processor lacks): the same weights on each.
  void use_simd_path(SimdPath path);
  // The beams the last scan given had scored.
  std::size_t beams_used() const { return likelihood_.beams_used(); }

 private:
  const FreeSpace& free_space_;
  LaserLikelihood likelihood_;
  Pose2 laser_base_;
  double update_distance_m_ = 0.0, update_angle_rad_ = 0.0;
  std::optional<Pose2> weighed_at_;     // the odometry's pose at the last scan weighed
  // The consistency test's sums of a block, over its possible samples (prior weight w).
  struct TestSums {
    double weight = 0.0, score = 0.0;                  // Σw, Σw·Σ log p
    double x = 0.0, y = 0.0, xx = 0.0, yy = 0.0;       // Σw·x, Σw·y, Σw·x², Σw·y² of the samples
    double scanner_x = 0.0, scanner_y = 0.0;           // Σw·x, Σw·y of their scanner's position
    double scanner_cos = 0.0, scanner_sin = 0.0;       // Σw·cos θ, Σw·sin θ of its heading
  };
  // Block b's samples (from b · kSampleBlock): each one's log w + Σ log p,
  // and the largest; with `test`, the test's sums too.
  double score_block(std::size_t b, const WeighingSet& set, const Pose2& X_sample_laser, TestSums* test);
  // The weighed scan's test sums, from the blocks' (in block order).
  WeighingSums test_sums(const std::vector<TestSums>& blocks) const;

  std::vector<double> log_likelihoods_; // a scan's, one a sample
  // Per block, from its first index on: its possible samples (by their place
  // in the block), their scanner poses and their sums Σ log p.
  std::vector<std::uint32_t> chosen_;
  std::vector<double> scanner_x_m_, scanner_y_m_, scanner_cos_, scanner_sin_, sums_;
  SimdPath simd_path_ = best_simd_path();
  std::optional<LaserBeamModel> test_sensor_;
  std::vector<TestSums> block_tests_;
  std::vector<double> block_partials_;  // one a block: a scan's largest log w + Σ log p, then its weight sum
};

}  // namespace driftlab
