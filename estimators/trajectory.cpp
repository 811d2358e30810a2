#include "estimators/trajectory.h"

#include <cstring>

namespace driftlab {

namespace {
std::uint64_t hash_double(double value, std::uint64_t hash) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int byte = 0; byte < 8; ++byte) {
    hash ^= (bits >> (8 * byte)) & 0xFFu;
    hash *= 0x100000001B3ULL;
  }
  return hash;
}
}  // namespace

std::uint64_t hash_trajectory(const Trajectory& trajectory, std::uint64_t hash) {
  for (const TimedPose& sample : trajectory) {
    for (const double value : {sample.t_s, sample.pose.x_m, sample.pose.y_m, sample.pose.theta_rad}) {
      hash = hash_double(value, hash);
    }
  }
  return hash;
}

std::uint64_t hash_covariances(const std::vector<Eigen::Matrix3d>& covariances, std::uint64_t hash) {
  for (const Eigen::Matrix3d& covariance : covariances) {
    for (int i = 0; i < 9; ++i) hash = hash_double(covariance(i), hash);
  }
  return hash;
}

}  // namespace driftlab
