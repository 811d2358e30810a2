// SPDX-License-Identifier: Apache-2.0
// A sample set's samples in bins of (x, y, θ), and the clusters the
// occupied bins form (bins that touch, 26 neighbours, θ wrapping round):
// what AMCL reports as its estimate (the heaviest cluster's mean and
// covariance) and what KLD-adaptive sampling counts (Fox 2003: the number
// of occupied bins sets the number of samples).
//
// A multimodal set's weighted mean lies between its modes, where the robot
// is not; the heaviest cluster's mean lies on one of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimators/pose2.h"
#include "estimators/sample_set.h"

namespace driftlab {

struct PoseBins {
  double cell_m = 0.5;                   // AMCL's 0.5 m
  double heading_rad = 0.17453292519943295;  // and 10°
  // The bin holding a pose, as one key (x and y in 24 bits each, θ in 16):
  // poses more than 8 million cells from the origin share keys.
  std::uint64_t key(const Pose2& pose) const;
  int heading_bins() const;  // round(2π / heading_rad), at least 1
};

struct SampleCluster {
  double weight = 0.0;  // the share of the set's weight, in [0, 1]
  std::size_t samples = 0;
  Pose2 mean;           // weighted; θ the circular mean
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // as SampleSet::covariance_about
};

// The clusters of a set with a positive total weight, heaviest first (ties
// in the order of their first sample). Θ(N) expected time.
std::vector<SampleCluster> cluster_samples(const SampleSet& set, const PoseBins& bins);

// The number of distinct bins among `poses`, counted as they are added.
class BinCounter {
 public:
  explicit BinCounter(const PoseBins& bins, std::size_t expected_poses);
  // True when the pose's bin was new.
  bool add(const Pose2& pose);
  std::size_t occupied() const { return occupied_; }

 private:
  PoseBins bins_;
  std::vector<std::uint64_t> slots_;  // open addressing; kEmpty where free
  std::size_t occupied_ = 0;
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
};

}  // namespace driftlab
