// SPDX-License-Identifier: Apache-2.0
#include "estimators/monte_carlo_localization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "estimators/laser_weigher.h"
#include "estimators/sine_table.h"
#include "estimators/sonar_weigher.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

// Checked before the cone table is built over it: a global start needs free space.
FreeSpace free_space_for(const Map2D& map, const MclSettings& settings) {
  FreeSpace space(map, settings.map_cell_m, settings.clearance_m);
  if (settings.global && space.free_cell_count() == 0) {
    throw std::invalid_argument("mcl: a global start needs free space in the map to spread the samples over");
  }
  return space;
}

// The sampled pose's settings with the filter's threads: the sensor update,
// the motion model and the roughening share them.
SampledPoseSettings with_threads(SampledPoseSettings samples, int threads) {
  samples.threads = threads > 0 ? threads : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  return samples;
}

}  // namespace

MonteCarloLocalization::MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                               OdometryCorrection correction, const Pose2& start,
                                               const SampledPoseSettings& samples, RandomStream random,
                                               std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                                               const MclSettings& settings, const LaserGeometry& laser)
    : SampledPoseEstimator(std::move(name), geometry, model, correction, start, with_threads(samples, settings.threads),
                           std::move(random)),
      settings_(settings),
      free_space_(free_space_for(*map, settings)) {
  const bool consistency_test = settings_.recovery == MclSettings::RecoveryMethod::kConsistencyTest;
  if (settings_.sensor == MclSettings::Sensor::kSonar) {
    // The consistency test's calibration (tens of milliseconds) on a thread
    // of its own while the weigher builds its cone table.
    auto monitor = std::async(std::launch::async, [&] {
      std::optional<ConsistencyMonitor> test;
      if (consistency_test) test.emplace(settings_.recovery_test);
      return test;
    });
    weigher_ = std::make_unique<SonarWeigher>(*map, free_space_, settings_, std::move(sonars_base), consistency_test);
    consistency_monitor_ = monitor.get();
  } else {
    std::optional<LaserBeamModelParameters> test_sensor;
    if (consistency_test) {
      // The scanner's own rate bounds the scans weighed a second, unless the settings say otherwise.
      if (!(settings_.recovery_test.readings_per_second > 0.0)) {
        settings_.recovery_test.readings_per_second = 1.0 / laser.period_s;
      }
      test_sensor = settings_.laser_test_sensor ? *settings_.laser_test_sensor : settings_.laser.beam;
      consistency_monitor_.emplace(settings_.recovery_test);
    }
    weigher_ = std::make_unique<LaserWeigher>(*map, free_space_, laser, settings_.laser, this->settings(), test_sensor);
  }
  SampleSet& set = mutable_samples();
  if (settings_.global) {
    for (Pose2& pose : set.mutable_poses()) pose = free_space_.sample_pose(this->random());
    // In the cone table's order, so the sensor update walks it in memory order.
    sort_by_table_cell(set.poses(), &scratch_poses_);
    set.mutable_poses().swap(scratch_poses_);
    samples_changed();
  }
}

double kld_sample_count(std::size_t occupied_bins, double epsilon, double delta) {
  if (occupied_bins < 2) return 0.0;
  const double k1 = static_cast<double>(occupied_bins - 1);
  const double z = normal_quantile(1.0 - delta);
  const double a = 2.0 / (9.0 * k1);
  const double cube = 1.0 - a + std::sqrt(a) * z;
  return k1 / (2.0 * epsilon) * cube * cube * cube;
}

const SonarConeTable& MonteCarloLocalization::cone_table() const {
  return dynamic_cast<const SonarWeigher&>(*weigher_).cone_table();
}

WeighingSet MonteCarloLocalization::weighing_set() {
  SampleSet& set = mutable_samples();
  return {set, parallel(), pending_motion(), odometry_now(), consistency_monitor_.has_value(),
          std::max<std::size_t>(1, set.size() / kTestedSamples)};
}

void MonteCarloLocalization::on_sonar(const SonarReading& reading) {
  after_reading(reading.t_s, weigher_->weigh_sonar(reading, weighing_set()), "sonar readings");
}

void MonteCarloLocalization::on_laser_scan(const LaserScan& scan) {
  after_reading(scan.t_s, weigher_->weigh_scan(scan, weighing_set()), "laser scans");
}

void MonteCarloLocalization::after_reading(double t_s, const Weighing& weighing, const char* readings) {
  switch (weighing.outcome) {
    case Weighing::Outcome::kIgnored:
    case Weighing::Outcome::kSkipped:
      return;
    case Weighing::Outcome::kRejected:
      events_.last_rejected_t_s = t_s;
      events_.rejected_what = readings;
      if (events_.rejected_readings++ == 0) log_event(t_s, weighing.rejection);
      return;
    case Weighing::Outcome::kWeighed:
      break;
  }
  // No sample can be where the reading says: with a recovery armed, that is being lost.
  if (weighing.none_possible && settings_.recovery != MclSettings::RecoveryMethod::kNone &&
      free_space_.free_cell_count() > 0) {
    log_event(t_s, "recovery: no sample is possible under the scan; the whole set is replaced from free space");
    std::vector<double>& weights = mutable_samples().mutable_weights();
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(weights.size()));
    inject_free_space_samples(t_s, 1.0);
    return;
  }
  after_weighing(t_s, weighing.total, weighing.log_mean_likelihood);
}

void MonteCarloLocalization::after_weighing(double t_s, const WeighingSums& total, double log_mean_likelihood) {
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  auto& weights = set.mutable_weights();
  if (!(total.weight > 0.0)) {
    // Every weight underflowed: keep the poses, forget the weights.
    ++events_.underflows;
    log_event(t_s, "every weight underflowed; weights reset to 1/N");
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
    samples_changed();
    return;
  }
  // Normalize; a weight under 1e-250 of the set's can never matter and is
  // set to 0 before it could reach the subnormals (slow arithmetic).
  // On the threads, a block each, the blocks' sums added in block order.
  const double scale = 1.0 / total.weight;
  block_partials_.resize(block_count());
  parallel().run(block_count(), [&](std::size_t b) {
    double squares = 0.0;  // of the normalized weights: (Σw)²/Σw² would underflow for weights of 1e-200
    for (std::size_t i = b * kSampleBlock, end = block_end(b); i < end; ++i) {
      const double w = weights[i] * scale;
      weights[i] = w < 1e-250 ? 0.0 : w;
      squares += weights[i] * weights[i];
    }
    block_partials_[b] = squares;
  });
  double sum_of_squares = 0.0;
  for (const double squares : block_partials_) sum_of_squares += squares;
  const double effective_size = 1.0 / sum_of_squares;  // (Σw)²/Σw², as SampleSet computes it, with Σw = 1
  samples_changed();
  bool lost = false;
  if (settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl) {
    lost = augmented_mcl_says_lost(log_mean_likelihood);
  } else if (settings_.recovery == MclSettings::RecoveryMethod::kConsistencyTest && total.tested_weight > 0.0) {
    // A set still spread out (finding the robot) makes no claim the test could refute.
    const double tw = total.tested_weight;
    const double mx = total.tested_x / tw, my = total.tested_y / tw;
    const double spread_m2 = total.tested_xx / tw - mx * mx + total.tested_yy / tw - my * my;
    if (spread_m2 < settings_.recovery_spread_m * settings_.recovery_spread_m) {
      lost = consistency_monitor_says_lost(t_s, total.tested_deviation / tw, total.tested_variance / tw);
    } else {
      consistency_monitor_->reset();
    }
  }
  if (lost && free_space_.free_cell_count() > 0) {
    const double share = settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl
                             ? 1.0 - w_fast_ / w_slow_  // Table 8.3's max(0, 1 − w_fast/w_slow)
                             : settings_.recovery_injected_share * consistency_monitor_->evidence();
    inject_free_space_samples(t_s, share);
    return;
  }
  if (effective_size < settings_.resample_ess_fraction * static_cast<double>(n)) resample_and_roughen();
}

void MonteCarloLocalization::sort_by_table_cell(const std::vector<Pose2>& from, std::vector<Pose2>* to) {
  const std::uint32_t rows = weigher_->row_count();
  if (rows == 0) {
    *to = from;  // the laser's field stays in cache in any order; the bench's baseline keeps resampling's order
    return;
  }
  cell_counts_.assign(static_cast<std::size_t>(rows) + 2, 0);  // one more for samples outside the table
  for (const Pose2& p : from) ++cell_counts_[weigher_->row_key(p.x_m, p.y_m) + 1];
  for (std::size_t r = 1; r < cell_counts_.size(); ++r) cell_counts_[r] += cell_counts_[r - 1];
  to->resize(from.size());
  for (const Pose2& p : from) (*to)[cell_counts_[weigher_->row_key(p.x_m, p.y_m)]++] = p;
}

void MonteCarloLocalization::pick_kld_adaptive() {
  const SampleSet& set = mutable_samples();
  const MclSettings::Kld& kld = settings_.kld;
  const CumulativeTable table(set.weights());  // Eq 5-6
  BinCounter bins(kld.bins, kld.max_count);
  scratch_poses_.clear();
  double needed = static_cast<double>(kld.min_count);
  while (scratch_poses_.size() < kld.max_count &&
         (scratch_poses_.size() < kld.min_count || static_cast<double>(scratch_poses_.size()) < needed)) {
    scratch_poses_.push_back(set.poses()[table.pick(random().uniform01())]);
    if (bins.add(scratch_poses_.back())) needed = kld_sample_count(bins.occupied(), kld.epsilon, kld.delta);
  }
}

void MonteCarloLocalization::resample_and_roughen() {
  SampleSet& set = mutable_samples();
  const std::size_t before = set.size();
  // The set's spread per axis, in one pass: weighted standard deviations of
  // x and y, and the circular one of θ, √(−2 ln R) for the mean resultant
  // length R.
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sc = 0.0, ss = 0.0;
  if (settings_.roughening > 0.0) {
    const SineTable& trig = SineTable::instance();
    for (std::size_t i = 0; i < before; ++i) {
      const Pose2& p = set.poses()[i];
      const double w = set.weights()[i];
      double c, s;
      trig.sincos(p.theta_rad, &c, &s);
      sw += w, sx += w * p.x_m, sy += w * p.y_m, sxx += w * p.x_m * p.x_m, syy += w * p.y_m * p.y_m;
      sc += w * c, ss += w * s;
    }
  }
  if (settings_.kld.enabled) {
    pick_kld_adaptive();
    set.mutable_poses().swap(scratch_poses_);
    set.mutable_weights().assign(set.size(), 1.0 / static_cast<double>(set.size()));
  } else {
    set.resample_systematic_in_place(random(), &scratch_poses_);
  }
  const std::size_t n = set.size();
  if (settings_.roughening > 0.0 && sw > 0.0) {
    const double mx = sx / sw, my = sy / sw;
    const double sd_x = std::sqrt(std::max(0.0, sxx / sw - mx * mx)), sd_y = std::sqrt(std::max(0.0, syy / sw - my * my));
    const double resultant = std::min(1.0, std::hypot(sc, ss) / sw);
    const double sd_theta = resultant > 0.0 ? std::sqrt(-2.0 * std::log(resultant)) : M_PI;
    // The regularized particle filter's Gaussian kernel, bandwidth h·σ per
    // axis with h = (4 / (N (d + 2)))^(1/(d + 4)), d = 3 (Musso, Oudjane and
    // Le Gland 2001), scaled by `roughening` (1 is optimal for one Gaussian
    // mode; a multimodal set wants less).
    const double h = settings_.roughening * std::pow(4.0 / (5.0 * static_cast<double>(n)), 1.0 / 7.0);
    // A block at a time, each with its own stream, as the motion model.
    const std::size_t blocks = block_count();
    std::vector<RandomStream>& streams = block_streams(blocks);
    std::vector<Pose2>& poses = set.mutable_poses();
    parallel().run(blocks, [&](std::size_t b) {
      RandomStream& random = streams[b];
      for (std::size_t i = b * kSampleBlock, end = block_end(b); i < end; ++i) {
        Pose2& q = poses[i];
        q.x_m += normal()(random, 0.0, h * sd_x);
        q.y_m += normal()(random, 0.0, h * sd_y);
        q.theta_rad = wrap_angle(q.theta_rad + normal()(random, 0.0, h * sd_theta));
      }
    });
  }
  // Resampling keeps the old order, the jitter moves samples across cells.
  sort_by_table_cell(set.poses(), &scratch_poses_);
  set.mutable_poses().swap(scratch_poses_);
  samples_changed();
}

bool MonteCarloLocalization::consistency_monitor_says_lost(double t_s, double deviation, double variance) {
  char what[200];
  switch (consistency_monitor_->add(deviation, variance)) {
    case ConsistencyMonitor::Verdict::kQuiet:
      return false;
    case ConsistencyMonitor::Verdict::kAlarm:
      std::snprintf(what, sizeof what, "recovery test: readings inconsistent with the samples (z = %.2f); re-testing on fresh readings",
                    consistency_monitor_->alarm_z());
      log_event(t_s, what);
      return false;
    case ConsistencyMonitor::Verdict::kCleared:
      std::snprintf(what, sizeof what, "recovery test: not confirmed by fresh readings (z = %.2f, p = %.3g, needed below %.3g)",
                    consistency_monitor_->confirmation_z(), consistency_monitor_->confirmation_p(),
                    consistency_monitor_->confirmation_level());
      log_event(t_s, what);
      return false;
    case ConsistencyMonitor::Verdict::kConfirmed:
      return true;
  }
  return false;
}

bool MonteCarloLocalization::augmented_mcl_says_lost(double log_mean_likelihood) {
  const double w_avg = std::exp(log_mean_likelihood);
  if (w_slow_ == 0.0) {
    w_slow_ = w_fast_ = w_avg;
    return false;
  }
  w_slow_ += settings_.recovery_alpha_slow * (w_avg - w_slow_);
  w_fast_ += settings_.recovery_alpha_fast * (w_avg - w_fast_);
  return w_fast_ / w_slow_ < settings_.recovery_ratio_threshold;
}

void MonteCarloLocalization::inject_free_space_samples(double t_s, double share) {
  // Replace a share of the set: resample it (KLD-adaptive: back up to its
  // most samples), then put free-space samples at evenly spaced places (the
  // resampled set is in the old set's order, so this thins every part of it
  // alike).
  SampleSet& set = mutable_samples();
  set.resample_systematic_in_place(random(), &scratch_poses_, settings_.kld.enabled ? settings_.kld.max_count : 0);
  const std::size_t n = set.size();
  const auto injected = std::min(n, static_cast<std::size_t>(std::lround(std::clamp(share, 0.0, 1.0) * static_cast<double>(n))));
  for (std::size_t k = 0; k < injected; ++k) set.mutable_poses()[k * n / injected] = free_space_.sample_pose(random());
  sort_by_table_cell(set.poses(), &scratch_poses_);
  set.mutable_poses().swap(scratch_poses_);
  samples_changed();
  ++events_.injections;
  char what[200];
  if (settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl) {
    std::snprintf(what, sizeof what, "recovery: w_fast/w_slow = %.3f; %zu of %zu samples replaced from free space",
                  w_fast_ / w_slow_, injected, n);
  } else {
    std::snprintf(what, sizeof what,
                  "recovery: confirmed by fresh readings (z = %.2f, p = %.3g below %.3g); %zu of %zu replaced from free space",
                  consistency_monitor_->confirmation_z(), consistency_monitor_->confirmation_p(),
                  consistency_monitor_->confirmation_level(), injected, n);
  }
  log_event(t_s, what);
  // Start the tests again, so one loss injects once.
  w_slow_ = w_fast_ = 0.0;
  if (consistency_monitor_) consistency_monitor_->reset();
}

void MonteCarloLocalization::log_event(double t_s, std::string what) {
  if (events_.log.size() < MclEvents::kMostLogged) events_.log.push_back({t_s, std::move(what)});
}

std::vector<EstimatorEvent> MonteCarloLocalization::events() const {
  std::vector<EstimatorEvent> out = events_.log;
  if (events_.rejected_readings > 1) {
    out.push_back({events_.last_rejected_t_s,
                   std::to_string(events_.rejected_readings) + " " + events_.rejected_what + " rejected in all"});
  }
  return out;
}

}  // namespace driftlab
