// SPDX-License-Identifier: Apache-2.0
#include "estimators/laser_weigher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimators/sine_table.h"

namespace driftlab {

LaserWeigher::LaserWeigher(const Map2D& map, const FreeSpace& free_space, const LaserGeometry& laser,
                           const LaserModelSettings& settings, const SampledPoseSettings& update_thresholds)
    : free_space_(free_space),
      likelihood_(map, laser, settings),
      laser_base_(laser.X_base_laser),
      update_distance_m_(update_thresholds.update_distance_m),
      update_angle_rad_(update_thresholds.update_angle_rad) {}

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
  const std::vector<Pose2>& poses = set.samples.poses();
  auto& weights = set.samples.mutable_weights();
  log_likelihoods_.resize(n);
  const std::size_t blocks = set.blocks();
  // Each sample's log w + Σ log p, and per block the largest.
  block_partials_.resize(blocks);
  set.parallel.run(blocks, [&](std::size_t b) {
    const SineTable& trig = SineTable::instance();
    double most = -std::numeric_limits<double>::infinity();
    for (std::size_t i = b * kSampleBlock, end = set.block_end(b); i < end; ++i) {
      const Pose2& p = poses[i];
      double c, s;
      trig.sincos(p.theta_rad, &c, &s);
      const double x = p.x_m + c * X_sample_laser.x_m - s * X_sample_laser.y_m;
      const double y = p.y_m + s * X_sample_laser.x_m + c * X_sample_laser.y_m;
      double lc, ls;
      trig.sincos(p.theta_rad + X_sample_laser.theta_rad, &lc, &ls);
      // A sample inside a wall or outside the building is a pose the robot cannot have.
      const bool possible = free_space_.enclosed(free_space_.cell_of({p.x_m, p.y_m}));
      const double prior = weights[i];
      const double l = possible && prior > 0.0 ? std::log(prior) + likelihood_.log_likelihood(x, y, lc, ls)
                                               : -std::numeric_limits<double>::infinity();
      log_likelihoods_[i] = l;
      most = std::max(most, l);
    }
    block_partials_[b] = most;
  });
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
