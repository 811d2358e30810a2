// SPDX-License-Identifier: Apache-2.0
// The sampled pose of §3.3-3.4: a sample set moved by the sampling motion
// model (Eq 3-4 to 3-7). For each sample i, draw
//   Δs_j ~ N(Δs, kR·s),   Δθ_j ~ N(Δθ, kθ·|Δθ|_turned + kD·s)     (Eq 3-4)
// and move it by Δs_j along θ_i + α, then turn it by Δθ_j        (Eq 3-7),
// where α is the extended motion's direction off the heading (§3.4). s and the
// amount turned enter only the variances: for a motion gathered over several
// encoder readings they are the distance travelled and the total turn, which
// the notes are approximations. An increment's own added covariance (a
// bridged gap's, wheel_odometry.h) is added to the pair's, summed likewise.
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimators/diff_drive_geometry.h"
#include "estimators/odometry_error_model.h"
#include "estimators/odometry_driven_estimator.h"
#include "estimators/normal_sampler.h"
#include "estimators/parallel_blocks.h"
#include "estimators/random_stream.h"
#include "estimators/sample_clusters.h"
#include "estimators/sample_set.h"
#include "estimators/sampled_pose_settings.h"
#include "estimators/systematic_error_prior.h"
#include "estimators/wheel_odometry.h"

namespace driftlab {

struct SampledMotion {
  OdometryIncrement increment;  // the mean motion, as one extended move
  double travelled_m = 0.0;     // s of Eq 3-4
  double turned_rad = 0.0;      // |Δθ| of Eq 3-4
};

// Moves samples [first, last) of `samples` (every one by default) by
// independent draws of the motion.
void sample_motion(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model,
                   RandomStream& random, const NormalSampler& normal = NormalSampler(), std::size_t first = 0,
                   std::size_t last = static_cast<std::size_t>(-1));

// A sample's own systematic error (systematic_error_prior.h): ε_s, ε_θ, ε_δ.
struct SampleSystematicError {
  double distance_scale = 0.0;
  double turn_scale = 0.0;
  double drift_rad_per_m = 0.0;
};

// sample_motion with each sample's mean motion off by its own systematic
// error (errors[i] for sample i), which then takes its random walk's step.
void sample_motion_with_systematic_error(SampleSet& samples, const SampledMotion& motion, const OdometryErrorModel& model,
                                         std::vector<SampleSystematicError>& errors, const SystematicErrorPrior& prior,
                                         RandomStream& random, const NormalSampler& normal, std::size_t first,
                                         std::size_t last);


// The clusters behind a heaviest-cluster estimate, when it was last made.
struct ClusterSummary {
  std::size_t clusters = 0;
  double chosen_weight = 0.0;  // the heaviest cluster's share of the set's weight
};

class SampledPoseEstimator : public OdometryDrivenEstimator {
 public:
  SampledPoseEstimator(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                       OdometryCorrection correction, const Pose2& start, const SampledPoseSettings& settings,
                       RandomStream random);
  Pose2 pose_map_base() const override;
  std::optional<Eigen::Matrix3d> covariance_map() const override;
  const SampleSet* sample_set() const override { return &samples_; }
  // Spreads the set about its start: each sample drawn from N(start, covariance)
  // (a start known to within a covariance; before any motion).
  void spread_start(const Eigen::Matrix3d& covariance);
  const SampledPoseSettings& settings() const { return settings_; }
  // For a heaviest-cluster estimate, its clusters; nullopt for the mean.
  std::optional<ClusterSummary> cluster_summary() const;
  // Carry the systematic error the correction may still hold: each sample
  // draws its own ε from the prior (from a stream of its own), moves by it,
  // and lets it wander by the prior's random walk. For a set that is never
  // resampled (`type: samples`); before any motion.
  void carry_systematic_error(const SystematicErrorPrior& prior);

 protected:
  // Moves the set by the odometry gathered since its last move (if any).
  void move_samples();
  // For subclasses that reweight or replace the set: the set, and a mark
  // that it changed (the mean and covariance are recomputed when next asked).
  SampleSet& mutable_samples() { return samples_; }
  RandomStream& random() { return random_; }
  const NormalSampler& normal() const { return normal_; }
  void samples_changed() { estimate_stale_ = true; }
  // The threads that share the work on the set, and the blocks they share
  // (of kSampleBlock samples, the last one shorter).
  ParallelBlocks& parallel() const { return *threads_; }
  std::size_t block_count() const { return (samples_.size() + kSampleBlock - 1) / kSampleBlock; }
  // One past block b's last sample (it starts at b · kSampleBlock).
  std::size_t block_end(std::size_t b) const { return std::min(samples_.size(), (b + 1) * kSampleBlock); }
  // Each block's own random stream, for blocks [0, blocks) (made as needed;
  // call it before handing the blocks out).
  std::vector<RandomStream>& block_streams(std::size_t blocks);
  // The odometry's motion since the set last moved, as a relative pose: a
  // sample's pose now, before the motion's noise is drawn, is sample ∘ this.
  Pose2 pending_motion() const { return odometry_at_move_.between(odometry_now_); }
  // The odometry's pose now, in its own frame (for a filter's own update rules).
  const Pose2& odometry_now() const { return odometry_now_; }

 private:
  void on_increment(const OdometryIncrement& step) override;
  OdometryErrorModel model_;
  SampledPoseSettings settings_;
  RandomStream random_;
  NormalSampler normal_;
  SampleSet samples_;
  void refresh_estimate() const;
  // The set's mean and covariance, computed when asked after a change: a
  // filter changes the set at every reading, a run asks at its record rate.
  mutable bool estimate_stale_ = false;
  mutable Pose2 mean_;
  mutable Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  mutable ClusterSummary clusters_;
  std::unique_ptr<ParallelBlocks> threads_;
  std::vector<RandomStream> block_streams_;
  std::optional<SystematicErrorPrior> systematic_prior_;
  std::vector<SampleSystematicError> systematic_errors_;  // a sample each, when carried
  mutable std::vector<SampleSet::MeanSums> mean_sums_;  // a block each, for refresh_estimate
  mutable std::vector<SampleSet::CovarianceSums> covariance_sums_;
  // Odometry since the last move of the set, in the odometry's own frame.
  Pose2 odometry_at_move_;
  Pose2 odometry_now_;
  double travelled_since_move_m_ = 0.0;
  double turned_since_move_rad_ = 0.0;
  IncrementVariance added_since_move_;
};

}  // namespace driftlab
