// SPDX-License-Identifier: Apache-2.0
#include "estimators/sampled_pose.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "estimators/dead_reckoning.h"
#include "estimators/gaussian_pose.h"
#include "estimators/sine_table.h"

namespace driftlab {

namespace {

// Eq 3-4 and 3-7 for samples [first, last): sample i's mean motion is
// mean_of(i) (its travel and turn), about which its draws are made; after(i)
// follows each move. One loop for the plain motion and for a sample's own
// systematic error, inlined into each.
template <typename MeanOf, typename After>
void draw_motions(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model, RandomStream& random,
                  const NormalSampler& normal, std::size_t first, std::size_t last, MeanOf mean_of, After after) {
  // The increment's own added covariance (a bridged gap's) joins the model's:
  // Δθ is drawn given Δs's draw, with the conditional mean and variance of
  // the pair's joint normal.
  const IncrementVariance& added = motion.increment.added;
  const double ds_var = model.range_variance_m2(motion.travelled_m) + added.s_m2;
  const double ds_sd = std::sqrt(ds_var);
  const double dtheta_given_ds = added.s_theta_m_rad != 0.0 ? added.s_theta_m_rad / ds_var : 0.0;
  const double dtheta_sd = std::sqrt(model.heading_variance_rad2(motion.travelled_m, motion.turned_rad) + added.theta_rad2 -
                                     dtheta_given_ds * added.s_theta_m_rad);
  const SineTable& trig = SineTable::instance();
  std::vector<Pose2>& poses = samples.mutable_poses();
  last = std::min(last, poses.size());
  for (std::size_t i = first; i < last; ++i) {
    Pose2& pose = poses[i];
    const auto [ds_mean, dtheta_mean] = mean_of(i);
    const double ds = normal(random, ds_mean, ds_sd);  // Eq 3-4
    const double dtheta = normal(random, dtheta_given_ds != 0.0 ? dtheta_mean + dtheta_given_ds * (ds - ds_mean) : dtheta_mean,
                                 dtheta_sd);
    const double direction = pose.theta_rad + motion.increment.alpha_rad;  // Eq 3-7
    double c, s;
    trig.sincos(direction, &c, &s);
    pose.x_m += ds * c;
    pose.y_m += ds * s;
    pose.theta_rad = wrap_angle(pose.theta_rad + dtheta);
    after(i);
  }
}

}  // namespace

void sample_motion(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model,
                   RandomStream& random, const NormalSampler& normal, std::size_t first, std::size_t last) {
  const OdometryIncrement& mean = motion.increment;
  draw_motions(
      samples, motion, model, random, normal, first, last,
      [&](std::size_t) { return std::pair{mean.delta_s_m, mean.delta_theta_rad}; }, [](std::size_t) {});
}

void sample_motion_with_systematic_error(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model,
                                         std::vector<SampleSystematicError>& errors, const SystematicErrorPrior& prior,
                                         RandomStream& random, const NormalSampler& normal, std::size_t first,
                                         std::size_t last) {
  const double walk_s = std::sqrt(prior.distance_scale_walk_per_m * motion.travelled_m);
  const double walk_theta = std::sqrt(prior.turn_scale_walk_per_rad * motion.turned_rad);
  const double walk_drift = std::sqrt(prior.drift_walk_rad2_per_m3 * motion.travelled_m);
  const OdometryIncrement& mean = motion.increment;
  draw_motions(
      samples, motion, model, random, normal, first, last,
      [&](std::size_t i) {  // the sample's own mean motion (systematic_error_prior.h)
        const SampleSystematicError& e = errors[i];
        return std::pair{(1.0 + e.distance_scale) * mean.delta_s_m,
                         (1.0 + e.turn_scale) * mean.delta_theta_rad + e.drift_rad_per_m * mean.delta_s_m};
      },
      [&](std::size_t i) {  // then its random walk's step
        SampleSystematicError& e = errors[i];
        if (walk_s > 0.0) e.distance_scale += normal(random, 0.0, walk_s);
        if (walk_theta > 0.0) e.turn_scale += normal(random, 0.0, walk_theta);
        if (walk_drift > 0.0) e.drift_rad_per_m += normal(random, 0.0, walk_drift);
      });
}

SampledPoseEstimator::SampledPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                           OdometryCorrection correction, const Pose2& start,
                                           const SampledPoseSettings& settings, RandomStream random)
    : OdometryDrivenEstimator(std::move(name), geometry, correction),
      model_(model),
      settings_(settings),
      random_(std::move(random)),
      normal_(settings.normal_sampler),
      samples_(std::vector<Pose2>(settings.count, start)),
      mean_(start),
      threads_(std::make_unique<ParallelBlocks>(std::max(1, settings.threads))) {}

void SampledPoseEstimator::carry_systematic_error(const SystematicErrorPrior& prior) {
  systematic_prior_ = prior;
  // A stream no block uses (blocks are numbered from 0 up to 10^4).
  RandomStream draws = random_.derived(std::uint64_t{1} << 40);
  systematic_errors_.resize(samples_.size());
  for (SampleSystematicError& e : systematic_errors_) {
    e.distance_scale = normal_(draws, 0.0, prior.distance_scale_sigma);
    e.turn_scale = normal_(draws, 0.0, prior.turn_scale_sigma);
    e.drift_rad_per_m = normal_(draws, 0.0, prior.drift_sigma_rad_per_m);
  }
}

std::vector<RandomStream>& SampledPoseEstimator::block_streams(std::size_t blocks) {
  while (block_streams_.size() < blocks) block_streams_.push_back(random_.derived(block_streams_.size()));
  return block_streams_;
}

void SampledPoseEstimator::spread_start(const Eigen::Matrix3d& covariance) {
  const Eigen::LLT<Eigen::Matrix3d> factor(covariance);
  if (factor.info() != Eigen::Success) throw std::invalid_argument("the start's covariance is not positive definite");
  const Eigen::Matrix3d L = factor.matrixL();
  for (Pose2& pose : samples_.mutable_poses()) {
    const Eigen::Vector3d z(random_.normal(0.0, 1.0), random_.normal(0.0, 1.0), random_.normal(0.0, 1.0));
    const Eigen::Vector3d d = L * z;
    pose = {mean_.x_m + d[0], mean_.y_m + d[1], wrap_angle(mean_.theta_rad + d[2])};
  }
  estimate_stale_ = true;
}

void SampledPoseEstimator::on_increment(const OdometryIncrement& step) {
  odometry_now_ = integrate_increment(odometry_now_, step.delta_s_m, step.delta_theta_rad, OdometryIntegration::kArc);
  travelled_since_move_m_ += std::abs(step.delta_s_m);
  turned_since_move_rad_ += std::abs(step.delta_theta_rad);
  added_since_move_ += step.added;
  if (travelled_since_move_m_ >= settings_.update_distance_m || turned_since_move_rad_ >= settings_.update_angle_rad) {
    move_samples();
  }
}

void SampledPoseEstimator::move_samples() {
  // §3.4: the odometry's net motion as one extended move, its direction α
  // taken relative to the heading so it applies to samples of any heading.
  SampledMotion motion;
  motion.increment = increment_between(odometry_at_move_, odometry_now_);
  motion.increment.added = added_since_move_;  // summed, as s and the turn are (§3.4's approximation)
  motion.travelled_m = travelled_since_move_m_;
  motion.turned_rad = turned_since_move_rad_;
  // A block at a time, each with its own stream: the same draws on any number of threads.
  const std::size_t blocks = block_count();
  std::vector<RandomStream>& streams = block_streams(blocks);
  threads_->run(blocks, [&](std::size_t b) {
    if (systematic_prior_) {
      sample_motion_with_systematic_error(samples_, motion, model_, systematic_errors_, *systematic_prior_, streams[b], normal_,
                                          b * kSampleBlock, block_end(b));
    } else {
      sample_motion(samples_, motion, model_, streams[b], normal_, b * kSampleBlock, block_end(b));
    }
  });
  estimate_stale_ = true;
  odometry_at_move_ = odometry_now_;
  travelled_since_move_m_ = 0.0;
  turned_since_move_rad_ = 0.0;
  added_since_move_ = {};
}

void SampledPoseEstimator::refresh_estimate() const {
  if (!estimate_stale_) return;
  estimate_stale_ = false;
  if (settings_.estimate == SampledPoseSettings::Estimate::kHeaviestCluster) {
    const std::vector<SampleCluster> clusters = cluster_samples(samples_, settings_.cluster_bins);
    if (!clusters.empty() && clusters.front().weight > 0.0) {
      mean_ = clusters.front().mean;
      covariance_ = clusters.front().covariance;
      clusters_ = {clusters.size(), clusters.front().weight};
      return;
    }
  }
  // Blocks' sums on the threads, added in block order.
  const std::size_t blocks = block_count();
  mean_sums_.resize(blocks);
  covariance_sums_.resize(blocks);
  threads_->run(blocks, [&](std::size_t b) {
    mean_sums_[b] = samples_.mean_sums(b * kSampleBlock, block_end(b));
  });
  SampleSet::MeanSums mean;
  for (const SampleSet::MeanSums& block : mean_sums_) mean.add(block);
  mean_ = mean.mean();
  threads_->run(blocks, [&](std::size_t b) {
    covariance_sums_[b] = samples_.covariance_sums_about(mean_, b * kSampleBlock, block_end(b));
  });
  SampleSet::CovarianceSums covariance;
  for (const SampleSet::CovarianceSums& block : covariance_sums_) covariance.add(block);
  covariance_ = covariance.covariance();
}

std::optional<ClusterSummary> SampledPoseEstimator::cluster_summary() const {
  if (settings_.estimate != SampledPoseSettings::Estimate::kHeaviestCluster) return std::nullopt;
  refresh_estimate();
  return clusters_;
}

std::optional<Eigen::Matrix3d> SampledPoseEstimator::covariance_map() const {
  refresh_estimate();
  if (travelled_since_move_m_ == 0.0 && turned_since_move_rad_ == 0.0) return covariance_;
  // The pose is the mean carried by the motion not yet applied to the set;
  // its covariance is the set's carried the same way, with the noise that
  // motion will draw (Eq 4.19, as the Gaussian pose propagates). The set's
  // own spread alone would claim a pose it has not moved yet exactly known.
  const OdometryIncrement pending = increment_between(odometry_at_move_, odometry_now_);
  const Eigen::Matrix3d F = exact_motion_jacobian(mean_.theta_rad, pending.delta_s_m, pending.alpha_rad);
  const double direction = mean_.theta_rad + pending.alpha_rad;
  Eigen::Matrix3d carried = F * covariance_ * F.transpose() +
                            motion_noise_covariance(model_, travelled_since_move_m_, turned_since_move_rad_, direction);
  if (!added_since_move_.is_zero()) carried += added_motion_covariance(added_since_move_, direction);
  return Eigen::Matrix3d(0.5 * (carried + carried.transpose()));  // symmetric to the bit, as the set's own
}

Pose2 SampledPoseEstimator::pose_map_base() const {
  refresh_estimate();
  // The set's mean carried along by the odometry not yet applied to it.
  return mean_.compose(odometry_at_move_.between(odometry_now_));
}

}  // namespace driftlab
