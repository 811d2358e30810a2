// SPDX-License-Identifier: Apache-2.0
// Markov localization with samples (§5.1-5.2): the sampled pose (prediction,
// Eq 5-2, by the sampling motion model) plus an update by every sonar
// reading (Eq 5-3/5-4): each sample's weight is multiplied by p(s | d, φ) of
// the sonar model, with d and φ those of the same cone as the simulator's
// sonar, looked up in a table precomputed from the map (SonarConeTable). The
// weights are kept normalized (a weight below 1e-250 of the set's counts as
// zero). A reading between moves of the set is weighed at each sample's pose
// carried along by the odometry since its last move; a sample whose sonar
// would lie inside a wall or outside the building (where the cone table has
// no cell) gets weight zero, the map's prior. The set is resampled
// (systematic, O(N); or KLD-adaptively) when its effective size falls below
// a fraction of N; when every weight underflows, the weights are reset and
// the count kept.
//
// The update runs in fixed blocks of samples on a few threads; each block
// locates its samples' cone-table entries a chunk at a time and prefetches
// them before reading any, and the set is kept in the table's cell order, so
// the update walks the table in memory order. Per-block sums are added in
// block order: the result is bit-identical for any thread count.
//
// Global localization starts from samples uniform over the map's free space.
// Kidnapped-robot recovery replaces a share of the samples by free-space
// ones when the readings say the set is lost. Two tests say so: augmented
// MCL (Thrun, Burgard and Fox, Probabilistic Robotics, Table 8.3: short- and
// long-term averages of the readings' likelihood, w_fast and w_slow, as
// AMCL), and, the default, a consistency test in the manner of a Kalman
// filter's innovation test (ConsistencyMonitor): each reading's
// log-likelihood at the samples against the mean and variance the sonar
// model predicts for it there, its alarms re-tested on fresh readings at a
// false-alarm rate stated per hour, a confirmed one replacing a share by the
// evidence. The averages of sonar likelihoods mix densities (echoes) with
// probabilities (max-range readings) and wander: in `kidnapped` they also
// fired while the samples were right. The test is measured against its own
// expectation and, one-sided, stays quiet under a model broader than the
// sensor; under the sensor's own model the set's spread makes readings score
// below it and it fires falsely. Neither notices a carry between look-alike
// corridors, where the readings fit both.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "estimators/consistency_monitor.h"
#include "estimators/free_space.h"
#include "estimators/laser_likelihood.h"
#include "estimators/parallel_blocks.h"
#include "estimators/sampled_pose.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "estimators/sonar_model.h"

namespace driftlab {

struct MclSettings {
  // What weighs the samples: the sonar ring (the notes' §5.4 model and the
  // cone table) or the laser (laser_likelihood.h); the other sensor's readings are ignored.
  enum class Sensor { kSonar, kLaser };
  Sensor sensor = Sensor::kSonar;
  LaserModelSettings laser;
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
  // reading any, and keep the set in the table's cell order (false: one at
  // a time, in the order resampling leaves them, as the bench's baseline).
  bool prefetch = true;
  bool cell_order = true;
  // KLD-adaptive sample counts (Fox 2003), as AMCL: at each resampling,
  // samples are drawn (by likelihood, one at a time) until their number
  // reaches kld_sample_count() of the bins they occupy, between min_count
  // and max_count. The set starts at max_count; a recovery refills it to
  // max_count before it replaces samples.
  struct Kld {
    bool enabled = false;
    std::size_t min_count = 500;
    std::size_t max_count = 10000;
    double epsilon = 0.01;  // the bound on the KL divergence (AMCL's kld_err)
    double delta = 0.01;    // ... which holds with probability 1 − δ
    PoseBins bins;          // 0.5 m and 10°, as AMCL
  };
  Kld kld;
  // Kidnapped-robot recovery: replace samples by free-space ones when the
  // readings say the set is lost.
  enum class RecoveryMethod { kNone, kConsistencyTest, kAugmentedMcl };
  RecoveryMethod recovery = RecoveryMethod::kNone;
  // kConsistencyTest (consistency_monitor.h): alarms re-tested on fresh
  // readings; a confirmed one replaces up to `recovery_injected_share` of
  // the set, that share times the evidence past the bound.
  ConsistencyMonitorSettings recovery_test;
  double recovery_injected_share = 1.0;
  double recovery_spread_m = 1.0;  // tested only while the samples' position spread (RMS) is under this
  // kAugmentedMcl (Table 8.3): averages of the readings' likelihood; lost
  // when w_fast/w_slow falls below the threshold (Table 8.3 uses 1).
  double recovery_alpha_slow = 0.001;
  double recovery_alpha_fast = 0.1;
  double recovery_ratio_threshold = 0.5;
};

// Fox 2003: the samples that keep the KL divergence between the sampled and
// the true posterior (a multinomial over `occupied_bins` bins) under
// `epsilon` with probability 1 − δ, by the Wilson–Hilferty approximation of
// the χ² quantile: (k−1)/(2ε)·(1 − 2/(9(k−1)) + √(2/(9(k−1)))·z)³ with z the
// upper 1 − δ quantile of the standard normal (2.326 for δ = 0.01; nav2's
// AMCL passes 0.99 itself where z belongs). 0 for one bin or none.
double kld_sample_count(std::size_t occupied_bins, double epsilon, double delta);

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
  // `sonars_base` are the transducers' poses in base_link, in the readings'
  // index order; `laser`, the scanner (present for a filter on the laser).
  MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                         OdometryCorrection correction, const Pose2& start, const SampledPoseSettings& samples,
                         RandomStream random, std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                         const MclSettings& settings, const LaserGeometry& laser = {});

  void on_sonar(const SonarReading& reading) override;
  // A laser scan (Eq 5-3/5-4 with the laser's likelihood): each sample's
  // weight w times p, as exp(log w + Σ log p − the set's largest of those),
  // then normalized. As AMCL, a scan is weighed only once the odometry has
  // moved update_distance_m or turned update_angle_rad since the last one
  // weighed: a standing robot's scans are not independent evidence.
  void on_laser_scan(const LaserScan& scan) override;
  const MclEvents& counts() const { return events_; }
  std::vector<EstimatorEvent> events() const override;
  const FreeSpace& free_space() const { return free_space_; }
  // The sonar's cone table (a filter on the sonar only).
  const SonarConeTable& cone_table() const { return *cone_table_; }

 private:
  // Systematic resampling (or KLD-adaptive picking), then the roughening jitter.
  void resample_and_roughen();
  // KLD-adaptive picks from the weighted set into scratch_poses_.
  void pick_kld_adaptive();
  // The recovery tests, fed once per reading; true means lost.
  bool consistency_monitor_says_lost(double t_s, double deviation, double variance);
  bool augmented_mcl_says_lost(double log_mean_likelihood);
  // Replaces `share` of the set by free-space samples.
  void inject_free_space_samples(double t_s, double share);
  void log_event(double t_s, std::string what);
  // Per block of kSampleBlock samples: the sums a reading's update needs, combined
  // in block order so that they do not depend on the thread count.
  struct BlockSums {
    double weight = 0.0;  // Σw·p over the block
    // The consistency test's sums over the tested samples (prior weight w):
    // Σw, Σw·(log p − its expectation), Σw·(the variance of log p), and the
    // weighted position moments for the set's spread.
    double tested_weight = 0.0, tested_deviation = 0.0, tested_variance = 0.0;
    double tested_x = 0.0, tested_y = 0.0, tested_xx = 0.0, tested_yy = 0.0;
  };
  struct ReadingGeometry;
  void weigh_block(std::size_t first, std::size_t last, const ReadingGeometry& reading, BlockSums* sums);
  // After a reading's weights: normalize, test for a lost set, resample. False when every weight underflowed.
  void after_weighing(double t_s, const BlockSums& total, double log_mean_likelihood);
  // Puts `from` into the cone table's cell order in `to` (a counting sort):
  // the next readings then walk the table in memory order.
  void sort_by_table_cell(const std::vector<Pose2>& from, std::vector<Pose2>* to);

  std::vector<Pose2> sonars_base_;
  MclSettings settings_;
  SonarModel sonar_model_;
  FreeSpace free_space_;
  std::shared_ptr<const SonarConeTable> cone_table_;  // the sonar's, shared with the process's other filters on the same map
  std::optional<LaserLikelihood> laser_;      // the laser's
  Pose2 laser_base_;
  std::vector<double> log_likelihoods_;       // a scan's, one a sample
  std::vector<double> block_partials_;  // one a block: a scan's largest log w + Σ log p, its weight sum; the squares of normalized weights
  std::optional<Pose2> laser_weighed_at_;     // the odometry's pose at the last scan weighed
  SonarLikelihoodRow likelihood_row_;
  std::vector<BlockSums> block_sums_;
  std::vector<Pose2> scratch_poses_;  // resampling's second pose array, kept between resamplings
  std::vector<std::uint32_t> cell_counts_;  // the counting sort's histogram, one per table row
  static constexpr std::size_t kTestedSamples = 256;  // the consistency test looks at about this many
  double w_slow_ = 0.0, w_fast_ = 0.0;
  std::optional<ConsistencyMonitor> consistency_monitor_;  // with the consistency test only (it calibrates itself, ~20 ms)
  MclEvents events_;
};

}  // namespace driftlab
