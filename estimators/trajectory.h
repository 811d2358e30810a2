// A time-stamped sequence of planar poses X_map_base.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimators/pose2.h"

namespace driftlab {

struct TimedPose {
  double t_s = 0.0;
  Pose2 pose;
};

using Trajectory = std::vector<TimedPose>;

}  // namespace driftlab

namespace driftlab {

// FNV-1a over the IEEE-754 bits of every (t, x, y, θ), chained from `hash`:
// equal hashes mean bit-identical trajectories.
std::uint64_t hash_trajectory(const Trajectory& trajectory,
                              std::uint64_t hash = 0xCBF29CE484222325ULL);
// The same over the nine entries of each covariance.
std::uint64_t hash_covariances(const std::vector<Eigen::Matrix3d>& covariances, std::uint64_t hash);

}  // namespace driftlab
