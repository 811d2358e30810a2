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

#include "estimators/sine_table.h"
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
      sonars_base_(std::move(sonars_base)),
      settings_(settings),
      sonar_model_(settings.sonar_model),
      free_space_(free_space_for(*map, settings)),
      likelihood_row_(sonar_model_, 0.01, 0) {
  const bool consistency_test = settings_.recovery == MclSettings::RecoveryMethod::kConsistencyTest;
  if (settings_.sensor == MclSettings::Sensor::kSonar) {
    // The consistency test's calibration and the row's moments (tens of
    // milliseconds each) on a thread of their own while the cone table builds.
    auto test_parts = std::async(std::launch::async, [&] {
      std::pair<std::optional<ConsistencyMonitor>, std::optional<SonarLikelihoodRow>> parts;
      if (consistency_test) parts.first.emplace(settings_.recovery_test), parts.second.emplace(sonar_model_);
      return parts;
    });
    cone_table_ = SonarConeTable::shared(
        *map, free_space_,
        SonarConeTableSettings{settings.sonar_model.max_range_m, settings.cone_half_angle_rad, settings.rays_per_cone,
                               settings.sonar_model.reflection_limit_rad, settings.heading_step_rad});
    auto parts = test_parts.get();
    if (parts.first) consistency_monitor_ = std::move(parts.first);
    if (parts.second) likelihood_row_ = std::move(*parts.second);
  } else {
    laser_.emplace(*map, laser, settings_.laser);
    laser_base_ = laser.X_base_laser;
    if (settings_.recovery == MclSettings::RecoveryMethod::kConsistencyTest) {
      throw std::invalid_argument("mcl: the consistency test weighs sonar readings; on the laser, use augmented_mcl");
    }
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

// What every sample's update shares for one reading.
struct MonteCarloLocalization::ReadingGeometry {
  Pose2 X_sample_sonar;  // each sample's sonar: sample ∘ (pending odometry ∘ mount)
  double mount_cos = 1.0, mount_sin = 0.0;
  bool consistency_test = false;  // the filter runs the consistency test: some samples feed it
  std::size_t test_stride = 1;    // every test_stride-th sample does
};

void MonteCarloLocalization::weigh_block(std::size_t first, std::size_t last, const ReadingGeometry& reading,
                                         BlockSums* sums) {
  const SineTable& trig = SineTable::instance();
  SampleSet& set = mutable_samples();
  const std::vector<Pose2>& poses = set.poses();
  std::vector<double>& weights = set.mutable_weights();
  const Pose2& X = reading.X_sample_sonar;
  // A chunk at a time: locate every sample's entry (and prefetch it), then
  // weigh them, so that the chunk's table loads are in flight together.
  constexpr std::size_t kChunk = 64;
  struct Located {
    SonarConeTable::Place place;
    double heading_rad, heading_cos, heading_sin;
    bool inside;
  };
  Located located[kChunk];
  bool surface[kChunk];
  double distance_m[kChunk], incidence_rad[kChunk], likelihood[kChunk];
  BlockSums block;
  // Every test_stride-th sample of the set (counted from 0) feeds the test:
  // a countdown, not a division a sample.
  std::size_t until_tested = (reading.test_stride - first % reading.test_stride) % reading.test_stride;
  for (std::size_t chunk = first; chunk < last; chunk += kChunk) {
    const std::size_t end = std::min(last, chunk + kChunk);
    for (std::size_t i = chunk; i < end; ++i) {
      const Pose2& p = poses[i];
      Located& l = located[i - chunk];
      double c, s;
      trig.sincos(p.theta_rad, &c, &s);
      const double x = p.x_m + c * X.x_m - s * X.y_m;
      const double y = p.y_m + s * X.x_m + c * X.y_m;
      l.heading_rad = p.theta_rad + X.theta_rad;
      l.heading_cos = c * reading.mount_cos - s * reading.mount_sin;
      l.heading_sin = s * reading.mount_cos + c * reading.mount_sin;
      l.inside = cone_table_->locate(x, y, l.heading_rad, &l.place);
      if (l.inside && settings_.prefetch) cone_table_->prefetch(l.place);
    }
    // Each sample's echo, then the likelihoods of the chunk's echoes at once.
    const std::size_t count = end - chunk;
    for (std::size_t k = 0; k < count; ++k) {
      const Located& l = located[k];
      BeamEcho echo;
      if (l.inside) cone_table_->resolve(l.place, l.heading_rad, l.heading_cos, l.heading_sin, &echo);
      surface[k] = echo.surface, distance_m[k] = echo.distance_m, incidence_rad[k] = echo.incidence_rad;
    }
    likelihood_row_.likelihoods(count, surface, distance_m, incidence_rad, likelihood);
    for (std::size_t i = chunk; i < end; ++i) {
      const std::size_t k = i - chunk;
      const bool tested = until_tested == 0;
      until_tested = tested ? reading.test_stride - 1 : until_tested - 1;
      // Inside a wall or outside the building: a pose the robot cannot have.
      const double p = located[k].inside ? likelihood[k] : 0.0;
      const double prior = weights[i];
      if (tested && reading.consistency_test && located[k].inside) {
        const LogLikelihoodMoments expected = likelihood_row_.moments(surface[k], distance_m[k], incidence_rad[k]);
        const Pose2& q = poses[i];
        block.tested_weight += prior, block.tested_deviation += prior * (std::log(p) - expected.mean);
        block.tested_variance += prior * expected.variance;
        block.tested_x += prior * q.x_m, block.tested_y += prior * q.y_m;
        block.tested_xx += prior * q.x_m * q.x_m, block.tested_yy += prior * q.y_m * q.y_m;
      }
      const double w = prior * p;  // Eq 5-4
      weights[i] = w;
      block.weight += w;
    }
  }
  *sums = block;
}

void MonteCarloLocalization::on_sonar(const SonarReading& reading) {
  if (!cone_table_) return;  // a filter on the laser
  // A sonar reads no 0 and nothing below its minimum range; such readings
  // (and NaN, infinite, or an unknown transducer) are faults, not evidence.
  if (reading.transducer < 0 || static_cast<std::size_t>(reading.transducer) >= sonars_base_.size() ||
      !std::isfinite(reading.range_m) || !(reading.range_m > 0.0) ||
      reading.range_m < sonar_model_.parameters().min_range_m) {
    events_.last_rejected_t_s = reading.t_s;
    if (events_.rejected_readings++ == 0) {
      log_event(reading.t_s,
                "rejected a sonar reading (NaN, 0, below the minimum range or of an unknown transducer); later ones are counted");
    }
    return;
  }
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  ReadingGeometry geometry;
  geometry.X_sample_sonar = pending_motion().compose(sonars_base_[static_cast<std::size_t>(reading.transducer)]);
  geometry.mount_cos = std::cos(geometry.X_sample_sonar.theta_rad);
  geometry.mount_sin = std::sin(geometry.X_sample_sonar.theta_rad);
  geometry.consistency_test = consistency_monitor_.has_value();
  geometry.test_stride = std::max<std::size_t>(1, n / kTestedSamples);
  // The reading's row (tens of microseconds) in a few parts on the threads.
  constexpr std::size_t kRowParts = 4;
  parallel().run(kRowParts, [&](std::size_t part) { likelihood_row_.set_reading(reading.range_m, part, kRowParts); });
  // The weights are kept normalized (Σw = 1), so Σw·p is the reading's
  // likelihood averaged over the set before it.
  const std::size_t blocks = block_count();
  block_sums_.resize(blocks);
  parallel().run(blocks, [&](std::size_t b) {
    weigh_block(b * kSampleBlock, block_end(b), geometry, &block_sums_[b]);
  });
  BlockSums total;
  for (const BlockSums& b : block_sums_) {
    total.weight += b.weight;
    total.tested_weight += b.tested_weight, total.tested_deviation += b.tested_deviation;
    total.tested_variance += b.tested_variance;
    total.tested_x += b.tested_x, total.tested_y += b.tested_y, total.tested_xx += b.tested_xx, total.tested_yy += b.tested_yy;
  }
  after_weighing(reading.t_s, total, std::log(total.weight));
}

void MonteCarloLocalization::on_laser_scan(const LaserScan& scan) {
  if (!laser_) return;  // a filter on the sonar
  if (!laser_->set_scan(scan)) {
    events_.last_rejected_t_s = scan.t_s;
    if (events_.rejected_readings++ == 0) {
      log_event(scan.t_s, "rejected a laser scan whose beam count is not the laser's; later ones are counted");
    }
    return;
  }
  if (laser_->beams_used() == 0) return;  // every beam at max range (the field scores none): no evidence
  if (laser_weighed_at_) {
    const Pose2 moved = laser_weighed_at_->between(odometry_now());
    if (std::hypot(moved.x_m, moved.y_m) < settings().update_distance_m &&
        std::abs(moved.theta_rad) < settings().update_angle_rad) {
      return;
    }
  }
  laser_weighed_at_ = odometry_now();
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  const Pose2 X_sample_laser = pending_motion().compose(laser_base_);
  const std::vector<Pose2>& poses = set.poses();
  auto& weights = set.mutable_weights();
  log_likelihoods_.resize(n);
  const std::size_t blocks = block_count();
  // Each sample's log w + Σ log p, and per block the largest.
  block_partials_.resize(blocks);
  parallel().run(blocks, [&](std::size_t b) {
    const SineTable& trig = SineTable::instance();
    double most = -std::numeric_limits<double>::infinity();
    for (std::size_t i = b * kSampleBlock, end = block_end(b); i < end; ++i) {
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
      const double l = possible && prior > 0.0 ? std::log(prior) + laser_->log_likelihood(x, y, lc, ls)
                                               : -std::numeric_limits<double>::infinity();
      log_likelihoods_[i] = l;
      most = std::max(most, l);
    }
    block_partials_[b] = most;
  });
  double most = -std::numeric_limits<double>::infinity();
  for (const double m : block_partials_) most = std::max(most, m);
  BlockSums total;
  if (std::isfinite(most)) {
    // Scaled by the largest, so that the best sample's weight is 1: sums of
    // hundreds of nats never underflow the lot.
    parallel().run(blocks, [&](std::size_t b) {
      double sum = 0.0;
      for (std::size_t i = b * kSampleBlock, end = block_end(b); i < end; ++i) {
        const double w = std::exp(log_likelihoods_[i] - most);
        weights[i] = w;
        sum += w;
      }
      block_partials_[b] = sum;
    });
    for (const double sum : block_partials_) total.weight += sum;  // in block order: the same for any thread count
  }
  // No sample can be where the scan says (each one inside a wall or outside
  // the building once moved): with a recovery armed, that is being lost.
  if (!(total.weight > 0.0) && settings_.recovery != MclSettings::RecoveryMethod::kNone &&
      free_space_.free_cell_count() > 0) {
    log_event(scan.t_s, "recovery: no sample is possible under the scan; the whole set is replaced from free space");
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
    inject_free_space_samples(scan.t_s, 1.0);
    return;
  }
  // The scan's likelihood averaged over the set (Σ w·p, the weights being
  // normalized), per beam used: the augmented test's averages would
  // otherwise swing with the beam count.
  const double log_mean = total.weight > 0.0 ? (std::log(total.weight) + most) / static_cast<double>(laser_->beams_used()) : 0.0;
  after_weighing(scan.t_s, total, log_mean);
}

void MonteCarloLocalization::after_weighing(double t_s, const BlockSums& total, double log_mean_likelihood) {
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
  if (!cone_table_ || !settings_.cell_order) {
    *to = from;  // the laser's field stays in cache in any order; the bench's baseline keeps resampling's order
    return;
  }
  const std::uint32_t rows = cone_table_->row_count();
  cell_counts_.assign(static_cast<std::size_t>(rows) + 2, 0);  // one more for samples outside the table
  for (const Pose2& p : from) ++cell_counts_[cone_table_->row_key(p.x_m, p.y_m) + 1];
  for (std::size_t r = 1; r < cell_counts_.size(); ++r) cell_counts_[r] += cell_counts_[r - 1];
  to->resize(from.size());
  for (const Pose2& p : from) (*to)[cell_counts_[cone_table_->row_key(p.x_m, p.y_m)]++] = p;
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
    out.push_back({events_.last_rejected_t_s, std::to_string(events_.rejected_readings) + " sonar readings rejected in all"});
  }
  return out;
}

}  // namespace driftlab
