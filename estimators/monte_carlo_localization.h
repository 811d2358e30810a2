// SPDX-License-Identifier: Apache-2.0
// Markov localization with samples (§5.1-5.2): the sampled pose (prediction,
// Eq 5-2, by the sampling motion model) plus an update by every reading of
// one sensor (Eq 5-3/5-4), done by a SampleWeigher: the sonar's cone table
// and the §5.4 model (sonar_weigher.h) or the laser's models
// (laser_weigher.h); the other sensor's readings are ignored. The weights
// are kept normalized (a weight below 1e-250 of the set's counts as zero). A
// reading between moves of the set is weighed at each sample's pose carried
// along by the odometry since its last move. The set is resampled
// (systematic, O(N); or KLD-adaptively) when its effective size falls below
// a fraction of N; when every weight underflows, the weights are reset and
// the count kept.
//
// The update, the motion model and the roughening run in fixed blocks of
// samples on a few threads; per-block sums are added in block order, so the
// result is bit-identical for any thread count. On the sonar the set is kept
// in the cone table's cell order, so the update walks the table in memory order.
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
// evidence. How the two compare on the shipped scenarios is in docs/model.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "estimators/consistency_monitor.h"
#include "estimators/free_space.h"
#include "estimators/laser_scan.h"
#include "estimators/map2d.h"
#include "estimators/mcl_settings.h"
#include "estimators/sample_weigher.h"
#include "estimators/sampled_pose.h"
#include "estimators/sonar_cone_table.h"

namespace driftlab {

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
  const char* rejected_what = "sonar readings";  // or "laser scans": what the filter weighs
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

  // A sonar reading or a laser scan: the weigher's update, then normalization,
  // the recovery's test and, when the set has thinned, resampling.
  void on_sonar(const SonarReading& reading) override;
  void on_laser_scan(const LaserScan& scan) override;
  const MclEvents& counts() const { return events_; }
  std::vector<EstimatorEvent> events() const override;
  const FreeSpace& free_space() const { return free_space_; }
  // The sonar's cone table (a filter on the sonar only).
  const SonarConeTable& cone_table() const;

 private:
  // What the weigher gets of the set for one reading.
  WeighingSet weighing_set();
  // After a reading's weighing: a rejection counted, or the weights carried on.
  // `readings`: what they were ("sonar readings", "laser scans"), for the events.
  void after_reading(double t_s, const Weighing& weighing, const char* readings);
  // After a reading's weights: normalize, test for a lost set, resample.
  void after_weighing(double t_s, const WeighingSums& total, double log_mean_likelihood);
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
  // Puts `from` into the weigher's row order in `to` (a counting sort): the
  // next readings then walk its table in memory order.
  void sort_by_table_cell(const std::vector<Pose2>& from, std::vector<Pose2>* to);

  MclSettings settings_;
  FreeSpace free_space_;
  std::unique_ptr<SampleWeigher> weigher_;  // the sensor update
  std::vector<double> block_partials_;  // one a block: the squares of normalized weights
  std::vector<Pose2> scratch_poses_;  // resampling's second pose array, kept between resamplings
  std::vector<std::uint32_t> cell_counts_;  // the counting sort's histogram, one per table row
  static constexpr std::size_t kTestedSamples = 256;  // the consistency test looks at about this many
  double w_slow_ = 0.0, w_fast_ = 0.0;
  std::optional<ConsistencyMonitor> consistency_monitor_;  // with the consistency test only (it calibrates itself, ~20 ms)
  MclEvents events_;
};

}  // namespace driftlab
