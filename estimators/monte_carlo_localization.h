// SPDX-License-Identifier: Apache-2.0
// Markov localization with samples (§5.1-5.2): the sampled pose (prediction,
// Eq 5-2, by the sampling motion model) plus an update by every sonar
// reading (Eq 5-3/5-4): each sample's weight is multiplied by p(s | d, φ) of
// the sonar model, with d and φ those of the same cone as the simulator's
// sonar, looked up in a table precomputed from the map (SonarConeTable), in
// log space. A reading between moves of the set is weighed at each sample's
// pose carried along by the odometry since its last move; a sample whose
// sonar would lie inside a wall or outside the building (where the cone table
// has no cell) gets weight zero, the map's prior. The set is
// resampled (systematic, O(N)) when its effective size falls below a
// fraction of N; when every weight underflows, the weights are reset and the
// count kept.
//
// Global localization starts from samples uniform over the map's free space.
// Kidnapped-robot recovery replaces a share of the samples by free-space
// ones when the readings say the set is lost. Two tests say so: augmented
// MCL (Thrun, Burgard and Fox, Probabilistic Robotics, Table 8.3: short- and
// long-term averages of the readings' likelihood, w_fast and w_slow, as
// AMCL), and, the default, a consistency test in the manner of a Kalman
// filter's innovation test: each reading's log-likelihood at the samples
// against the mean and variance the sonar model predicts for it there. The
// averages of sonar likelihoods mix densities (echoes) with probabilities
// (max-range readings) and wander: in `kidnapped` they also fired while the
// samples were right. The test is measured against its own expectation and,
// one-sided, stays quiet under a model broader than the sensor; under the
// sensor's own model the set's spread makes readings score below it and it
// fires falsely. Neither notices a carry between look-alike corridors, where
// the readings fit both.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "estimators/free_space.h"
#include "estimators/parallel_blocks.h"
#include "estimators/sampled_pose.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "estimators/sonar_model.h"

namespace driftlab {

struct MclSettings {
  SonarModelParameters sonar_model;  // the filter's own belief about its sonars
  double cone_half_angle_rad = 0.2617993877991494;
  int rays_per_cone = 7;
  double resample_ess_fraction = 0.5;
  // After each resampling, jitter the samples by a fraction of the
  // regularized filter's kernel (see resample_and_roughen): without it a set
  // that collapses onto the few samples near a pose loses the diversity to
  // find the true one. 0 turns it off.
  double roughening = 0.5;
  // Start from samples uniform over free space instead of the known start
  // (the constructor throws std::invalid_argument when the map has none).
  bool global = false;
  double clearance_m = 0.2;       // free space keeps the robot's centre this far from surfaces
  double map_cell_m = 0.1;        // the free-space grid and the cone table's cells
  double heading_step_rad = 0.08726646259971647;  // the cone table's headings (5°)
  // Threads that share the sensor update (0: one per core, at most 8; a
  // scenario's 0 counts the cores this process may use). The weights are
  // bit-identical for any count.
  int threads = 0;
  // Locate a chunk of samples' cone-table entries and prefetch them before
  // reading any (false: one at a time, as the bench's baseline does).
  bool prefetch = true;
  // Kidnapped-robot recovery: replace samples by free-space ones when the
  // readings say the set is lost.
  enum class RecoveryMethod { kNone, kConsistencyTest, kAugmentedMcl };
  RecoveryMethod recovery = RecoveryMethod::kNone;
  // kConsistencyTest: each reading's log-likelihood against what the sonar
  // model expects it to be where the samples are; lost when the sum over
  // about `window` readings lies `z` standard deviations below its mean, or
  // the sum over about `slow_window` readings `slow_z` below.
  double recovery_window_readings = 32.0;    // two turns of a 16-sonar ring
  double recovery_z = 3.09;                  // one-sided 0.1%
  double recovery_slow_window_readings = 512.0;  // and a longer memory, 32 turns
  double recovery_slow_z = 2.33;                 // one-sided 1%
  double recovery_injected_share = 0.5;
  double recovery_spread_m = 1.0;  // tested only while the samples' position spread (RMS) is under this
  // kAugmentedMcl (Table 8.3): averages of the readings' likelihood; lost
  // when w_fast/w_slow falls below the threshold (Table 8.3 uses 1).
  double recovery_alpha_slow = 0.001;
  double recovery_alpha_fast = 0.1;
  double recovery_ratio_threshold = 0.5;
};

// What the filter did during a run, for the run's events.
struct MclEvents {
  int underflows = 0;       // readings after which every weight had underflowed
  int injections = 0;       // recoveries that replaced samples by free-space ones
  int rejected_readings = 0;  // NaN, infinite, 0, below the minimum range, or of an unknown transducer
  double last_rejected_t_s = 0.0;
  std::vector<EstimatorEvent> log;  // the first kMostLogged of them, each with its time
  static constexpr std::size_t kMostLogged = 200;
};

class MonteCarloLocalization final : public SampledPoseEstimator {
 public:
  // `sonars_base` are the transducers' poses in base_link, in the readings' index order.
  MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                         OdometryCorrection correction, const Pose2& start, const SampledPoseSettings& samples,
                         RandomStream random, std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                         const MclSettings& settings);

  void on_sonar(const SonarReading& reading) override;
  const MclEvents& counts() const { return events_; }
  std::vector<EstimatorEvent> events() const override;
  const FreeSpace& free_space() const { return free_space_; }
  const SonarConeTable& cone_table() const { return cone_table_; }

 private:
  // Systematic resampling, then the roughening jitter.
  void resample_and_roughen();
  // The recovery tests, fed once per reading; true means lost.
  bool consistency_test_says_lost(double deviation, double variance);
  bool augmented_mcl_says_lost(double log_mean_likelihood);
  void inject_free_space_samples(double t_s);
  void log_event(double t_s, std::string what);
  // Per block of kBlock samples: the sums a reading's update needs, combined
  // in block order so that they do not depend on the thread count.
  struct BlockSums {
    double weight = 0.0, weight_sq = 0.0;  // Σw·p and Σ(w·p)² over the block
    // The consistency test's sums over the tested samples (prior weight w):
    // Σw, Σw·(log p − its expectation), Σw·(the variance of log p), and the
    // weighted position moments for the set's spread.
    double tested_weight = 0.0, tested_deviation = 0.0, tested_variance = 0.0;
    double tested_x = 0.0, tested_y = 0.0, tested_xx = 0.0, tested_yy = 0.0;
  };
  struct ReadingGeometry;
  void weigh_block(std::size_t first, std::size_t last, const ReadingGeometry& reading, BlockSums* sums);
  // Puts `from` into the cone table's cell order in `to` (a counting sort):
  // the next readings then walk the table in memory order.
  void sort_by_table_cell(const std::vector<Pose2>& from, std::vector<Pose2>* to);

  std::vector<Pose2> sonars_base_;
  MclSettings settings_;
  SonarModel sonar_model_;
  FreeSpace free_space_;
  SonarConeTable cone_table_;
  SonarLikelihoodRow likelihood_row_;
  std::unique_ptr<ParallelBlocks> threads_;
  static constexpr std::size_t kBlock = 2048;  // samples per block of the update
  std::vector<BlockSums> block_sums_;
  std::vector<Pose2> scratch_poses_;  // resampling's second pose array, kept between resamplings
  std::vector<std::uint32_t> cell_counts_;  // the counting sort's histogram, one per table row
  static constexpr std::size_t kTestedSamples = 256;  // the consistency test looks at about this many
  double w_slow_ = 0.0, w_fast_ = 0.0;
  std::array<double, 2> test_deviation_{}, test_variance_{};  // the consistency test's two memories
  double last_test_z_ = 0.0;
  int readings_tested_ = 0;
  MclEvents events_;
};

}  // namespace driftlab
