// SPDX-License-Identifier: Apache-2.0
#include "estimators/monte_carlo_localization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/sine_table.h"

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

}  // namespace

MonteCarloLocalization::MonteCarloLocalization(std::string name, DiffDriveGeometry geometry, OdometryErrorModel model,
                                               OdometryCorrection correction, const Pose2& start,
                                               const SampledPoseSettings& samples, RandomStream random,
                                               std::shared_ptr<const Map2D> map, std::vector<Pose2> sonars_base,
                                               const MclSettings& settings)
    : SampledPoseEstimator(std::move(name), geometry, model, correction, start, samples, std::move(random)),
      sonars_base_(std::move(sonars_base)),
      settings_(settings),
      sonar_model_(settings.sonar_model),
      free_space_(free_space_for(*map, settings)),
      cone_table_(*map, free_space_,
                  SonarConeTableSettings{settings.sonar_model.max_range_m, settings.cone_half_angle_rad,
                                         settings.rays_per_cone, settings.sonar_model.reflection_limit_rad,
                                         settings.heading_step_rad}),
      likelihood_row_(sonar_model_) {
  SampleSet& set = mutable_samples();
  if (settings_.global) {
    for (Pose2& pose : set.mutable_poses()) pose = free_space_.sample_pose(this->random());
    // In map order (cell, then heading), so the sensor update walks the cone
    // table roughly in memory order; resampling keeps the order.
    auto key = [&](const Pose2& p) {
      return free_space_.cell_of({p.x_m, p.y_m}) * 64 + static_cast<std::int64_t>((p.theta_rad + M_PI) * (32.0 / M_PI));
    };
    std::stable_sort(set.mutable_poses().begin(), set.mutable_poses().end(),
                     [&](const Pose2& a, const Pose2& b) { return key(a) < key(b); });
    samples_changed();
  }
  log_weights_.assign(set.size(), 0.0);
  log_weight_sum_ = static_cast<double>(set.size());
}

void MonteCarloLocalization::on_sonar(const SonarReading& reading) {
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
  // Each sample's sonar: sample ∘ (pending odometry ∘ mount).
  const Pose2 X_sample_sonar = pending_motion().compose(sonars_base_[static_cast<std::size_t>(reading.transducer)]);
  const double mount_cos = std::cos(X_sample_sonar.theta_rad), mount_sin = std::sin(X_sample_sonar.theta_rad);
  likelihood_row_.set_reading(reading.range_m);
  const SineTable& trig = SineTable::instance();
  const std::vector<Pose2>& poses = set.poses();
  double top = -std::numeric_limits<double>::infinity();
  // The consistency test's sums over every stride-th sample (prior weight w):
  // Σw, Σw·(log p − its expectation), Σw·(the variance of log p).
  const std::size_t stride = std::max<std::size_t>(1, n / kTestedSamples);
  double tested_weight = 0.0, tested_deviation = 0.0, tested_variance = 0.0;
  double tested_x = 0.0, tested_y = 0.0, tested_xx = 0.0, tested_yy = 0.0;  // for the set's spread
  std::size_t until_tested = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2& p = poses[i];
    double c, s;
    trig.sincos(p.theta_rad, &c, &s);
    const double x = p.x_m + c * X_sample_sonar.x_m - s * X_sample_sonar.y_m;
    const double y = p.y_m + s * X_sample_sonar.x_m + c * X_sample_sonar.y_m;
    const double heading_cos = c * mount_cos - s * mount_sin, heading_sin = s * mount_cos + c * mount_sin;
    BeamEcho echo;
    if (!cone_table_.lookup(x, y, p.theta_rad + X_sample_sonar.theta_rad, heading_cos, heading_sin, &echo)) {
      // Inside a wall or outside the building: a pose the robot cannot have.
      log_weights_[i] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double log_p = likelihood_row_.log_likelihood(echo.surface, echo.distance_m, echo.incidence_rad);
    if (until_tested-- == 0) {
      until_tested = stride - 1;
      const double w = std::exp(log_weights_[i]);
      const LogLikelihoodMoments expected = likelihood_row_.moments(echo.surface, echo.distance_m, echo.incidence_rad);
      tested_weight += w, tested_deviation += w * (log_p - expected.mean), tested_variance += w * expected.variance;
      tested_x += w * p.x_m, tested_y += w * p.y_m, tested_xx += w * p.x_m * p.x_m, tested_yy += w * p.y_m * p.y_m;
    }
    log_weights_[i] += log_p;  // Eq 5-4
    top = std::max(top, log_weights_[i]);
  }
  auto& weights = set.mutable_weights();
  if (!std::isfinite(top)) {
    // Every weight underflowed: keep the poses, forget the weights.
    ++events_.underflows;
    log_event(reading.t_s, "every weight underflowed; weights reset to 1/N");
    std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
    std::fill(weights.begin(), weights.end(), 1.0 / static_cast<double>(n));
    log_weight_sum_ = static_cast<double>(n);
    samples_changed();
    return;
  }
  double sum = 0.0, sum_of_squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    log_weights_[i] -= top;
    const double w = std::exp(log_weights_[i]);
    weights[i] = w;
    sum += w;
    sum_of_squares += w * w;
  }
  const double scale = 1.0 / sum;
  for (double& w : weights) w *= scale;
  const double effective_size = sum * sum / sum_of_squares;  // (Σw)²/Σw², as SampleSet computes it
  samples_changed();
  // The reading's likelihood averaged over the set before it: Σ w·p / Σ w.
  const double log_mean_likelihood = top + std::log(sum) - std::log(log_weight_sum_);
  log_weight_sum_ = sum;
  bool lost = false;
  if (settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl) {
    lost = augmented_mcl_says_lost(log_mean_likelihood);
  } else if (settings_.recovery == MclSettings::RecoveryMethod::kConsistencyTest && tested_weight > 0.0) {
    // A set still spread out (finding the robot) makes no claim the test could refute.
    const double mx = tested_x / tested_weight, my = tested_y / tested_weight;
    const double spread_m2 = tested_xx / tested_weight - mx * mx + tested_yy / tested_weight - my * my;
    if (spread_m2 < settings_.recovery_spread_m * settings_.recovery_spread_m) {
      lost = consistency_test_says_lost(tested_deviation / tested_weight, tested_variance / tested_weight);
    } else {
      test_deviation_ = test_variance_ = {0.0, 0.0};
      readings_tested_ = 0;
    }
  }
  if (lost && free_space_.free_cell_count() > 0) {
    inject_free_space_samples(reading.t_s);
    return;
  }
  if (effective_size < settings_.resample_ess_fraction * static_cast<double>(n)) {
    resample_and_roughen();
    std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
    log_weight_sum_ = static_cast<double>(n);
  }
}

void MonteCarloLocalization::resample_and_roughen() {
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  // The set's spread per axis, in one pass: weighted standard deviations of
  // x and y, and the circular one of θ, √(−2 ln R) for the mean resultant
  // length R (the table's trigonometry is plenty for a kernel's width).
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sc = 0.0, ss = 0.0;
  if (settings_.roughening > 0.0) {
    const SineTable& trig = SineTable::instance();
    for (std::size_t i = 0; i < n; ++i) {
      const Pose2& p = set.poses()[i];
      const double w = set.weights()[i];
      double c, s;
      trig.sincos(p.theta_rad, &c, &s);
      sw += w, sx += w * p.x_m, sy += w * p.y_m, sxx += w * p.x_m * p.x_m, syy += w * p.y_m * p.y_m;
      sc += w * c, ss += w * s;
    }
  }
  set.resample_systematic_in_place(random(), &scratch_poses_);
  if (!(settings_.roughening > 0.0) || !(sw > 0.0)) return;
  const double mx = sx / sw, my = sy / sw;
  const double sd_x = std::sqrt(std::max(0.0, sxx / sw - mx * mx)), sd_y = std::sqrt(std::max(0.0, syy / sw - my * my));
  const double resultant = std::min(1.0, std::hypot(sc, ss) / sw);
  const double sd_theta = resultant > 0.0 ? std::sqrt(-2.0 * std::log(resultant)) : M_PI;
  // The regularized particle filter's Gaussian kernel, bandwidth h·σ per
  // axis with h = (4 / (N (d + 2)))^(1/(d + 4)), d = 3 (Musso, Oudjane and
  // Le Gland 2001), scaled by `roughening` (1 is optimal for one Gaussian
  // mode; a multimodal set wants less).
  const double h = settings_.roughening * std::pow(4.0 / (5.0 * static_cast<double>(n)), 1.0 / 7.0);
  for (Pose2& q : set.mutable_poses()) {
    q.x_m += random().normal(0.0, h * sd_x);
    q.y_m += random().normal(0.0, h * sd_y);
    q.theta_rad = wrap_angle(q.theta_rad + random().normal(0.0, h * sd_theta));
  }
}

bool MonteCarloLocalization::consistency_test_says_lost(double deviation, double variance) {
  // Under a right belief each reading's deviation has mean 0 and the given
  // variance. Standardized, and clipped at ±kClip (a sonar's log-likelihood
  // has a long lower tail: one false positive must not read as a kidnapping,
  // many poor readings still do), their exponentially weighted sum over about
  // a window of readings is near N(0, Σλ²ᵏ) or above. Far below it, the
  // readings are worse than the belief allows: the robot is not where the
  // samples are.
  constexpr double kClip = 2.5;
  const double standardized = variance > 0.0 ? std::clamp(deviation / std::sqrt(variance), -kClip, kClip) : 0.0;
  // Two memories: about a window of readings (a sudden loss), and a longer
  // one with a laxer bound (a few sonars out of place, turn after turn, as in
  // a look-alike room: its z sits near −2.7 there, and near +3.5 while the
  // samples are right).
  const double windows[2] = {settings_.recovery_window_readings, settings_.recovery_slow_window_readings};
  const double bounds[2] = {settings_.recovery_z, settings_.recovery_slow_z};
  bool lost = false;
  for (std::size_t k = 0; k < 2; ++k) {
    const double keep = 1.0 - 1.0 / windows[k];
    test_deviation_[k] = keep * test_deviation_[k] + standardized;
    test_variance_[k] = keep * keep * test_variance_[k] + 1.0;
    const double z = test_deviation_[k] / std::sqrt(test_variance_[k]);
    if (z < -bounds[k]) {
      lost = true;
      last_test_z_ = z;
    }
  }
  return ++readings_tested_ >= settings_.recovery_window_readings && lost;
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

void MonteCarloLocalization::inject_free_space_samples(double t_s) {
  // Replace a share of the set: resample it, then put free-space samples at
  // evenly spaced places (the resampled set is in the old set's order, so
  // this thins every part of it alike).
  SampleSet& set = mutable_samples();
  const std::size_t n = set.size();
  const double share = settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl
                           ? 1.0 - w_fast_ / w_slow_  // Table 8.3's max(0, 1 − w_fast/w_slow)
                           : settings_.recovery_injected_share;
  const auto injected = std::min(n, static_cast<std::size_t>(std::lround(share * static_cast<double>(n))));
  set.resample_systematic_in_place(random(), &scratch_poses_);
  for (std::size_t k = 0; k < injected; ++k) set.mutable_poses()[k * n / injected] = free_space_.sample_pose(random());
  std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  log_weight_sum_ = static_cast<double>(n);
  samples_changed();
  ++events_.injections;
  char what[200];
  if (settings_.recovery == MclSettings::RecoveryMethod::kAugmentedMcl) {
    std::snprintf(what, sizeof what, "recovery: w_fast/w_slow = %.3f; %zu of %zu samples replaced from free space",
                  w_fast_ / w_slow_, injected, n);
  } else {
    std::snprintf(what, sizeof what, "recovery: readings inconsistent with the samples (z = %.2f); %zu of %zu replaced from free space",
                  last_test_z_, injected, n);
  }
  log_event(t_s, what);
  // Start the tests again, so one loss injects once.
  w_slow_ = w_fast_ = 0.0;
  test_deviation_ = test_variance_ = {0.0, 0.0};
  readings_tested_ = 0;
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
