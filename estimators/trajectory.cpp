// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory.h"

#include <cstring>

namespace driftlab {

namespace {
std::uint64_t hash_word(std::uint64_t bits, std::uint64_t hash) {
  for (int byte = 0; byte < 8; ++byte) {
    hash ^= (bits >> (8 * byte)) & 0xFFu;
    hash *= 0x100000001B3ULL;
  }
  return hash;
}

std::uint64_t hash_double(double value, std::uint64_t hash) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return hash_word(bits, hash);
}
}  // namespace

std::uint64_t hash_timed_pose(const TimedPose& sample, std::uint64_t hash) {
  for (const double value : {sample.t_s, sample.pose.x_m, sample.pose.y_m, sample.pose.theta_rad}) {
    hash = hash_double(value, hash);
  }
  return hash;
}

std::uint64_t hash_covariance(const Eigen::Matrix3d& covariance, std::uint64_t hash) {
  for (int i = 0; i < 9; ++i) hash = hash_double(covariance(i), hash);
  return hash;
}

std::uint64_t combine_hashes(const std::vector<std::uint64_t>& hashes) {
  std::uint64_t hash = kFnvOffsetBasis;
  for (const std::uint64_t h : hashes) hash = hash_word(h, hash);
  return hash;
}

}  // namespace driftlab
