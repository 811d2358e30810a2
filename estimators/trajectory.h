// SPDX-License-Identifier: Apache-2.0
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

// FNV-1a over IEEE-754 bits, chained from `hash`, one sample at a time so a
// run of any length is hashed as it goes: equal hashes mean bit-identical data.
constexpr std::uint64_t kFnvOffsetBasis = 0xCBF29CE484222325ULL;
// (t, x, y, θ).
std::uint64_t hash_timed_pose(const TimedPose& sample, std::uint64_t hash);
// The nine entries of a covariance.
std::uint64_t hash_covariance(const Eigen::Matrix3d& covariance, std::uint64_t hash);
// Several streams' hashes into one, in order.
std::uint64_t combine_hashes(const std::vector<std::uint64_t>& hashes);

}  // namespace driftlab
