// SPDX-License-Identifier: Apache-2.0
// The sampled pose's settings (sampled_pose.h): the set's size, when it
// moves, how its draws are made and what it reports as its estimate.
#pragma once

#include <cstddef>

#include "estimators/normal_sampler.h"
#include "estimators/sample_clusters.h"

namespace driftlab {

struct SampledPoseSettings {
  std::size_t count = 1000;
  // The set moves once the robot has travelled or turned this far since the
  // last move (as AMCL's update thresholds); between moves the estimate is
  // the set's mean carried along by the pending odometry.
  double update_distance_m = 0.05;
  double update_angle_rad = 0.05;
  NormalSamplerKind normal_sampler = NormalSamplerKind::kPolar;  // the motion model's draws (and the filter's jitter)
  // The estimate: the set's weighted mean and covariance, or those of its
  // heaviest cluster of touching bins (as AMCL reports).
  enum class Estimate { kMean, kHeaviestCluster };
  Estimate estimate = Estimate::kMean;
  PoseBins cluster_bins;
  // Threads that move the set and sum its mean and covariance (≥ 1). The
  // set is cut into blocks of kSampleBlock samples, each with a random
  // stream of its own (RandomStream::derived) and its own partial sums,
  // added in block order: the result is bit-identical for any count.
  int threads = 1;
};

// Samples per block of the work the sampled pose (and the filter) share out over threads.
inline constexpr std::size_t kSampleBlock = 1024;

}  // namespace driftlab
