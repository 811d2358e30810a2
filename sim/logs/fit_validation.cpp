// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/fit_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "estimators/statistics.h"
#include "sim/config/config_error.h"
#include "sim/estimator_types/gaussian_type.h"

namespace driftlab {

namespace {

// The odometry of [t0_s, t1_s] as a log of its own: its first record is
// where the replay starts (a tick count is its baseline; an increment, which
// ends there, moved before it and is left out).
OdometryLog odometry_between(const OdometryLog& log, double t0_s, double t1_s) {
  OdometryLog part;
  part.format = log.format;
  std::vector<bool> unintegrated(log.size(), false), bridged(log.size(), false);
  for (std::size_t i : log.unintegrated) unintegrated[i] = true;
  for (std::size_t i : log.bridged) bridged[i] = true;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double t = log.stamp(i);
    if (t < t0_s || t > t1_s) continue;
    if (log.format == OdometryLogFormat::kTicks) {
      part.ticks.push_back(log.ticks[i]);
    } else {
      TimedIncrement step = log.increments[i];
      if (part.increments.empty()) step.increment = OdometryIncrement{};
      if (unintegrated[i]) part.unintegrated.push_back(part.increments.size());
      if (bridged[i] && !part.increments.empty()) part.bridged.push_back(part.increments.size());  // its variance with it
      part.increments.push_back(step);
    }
  }
  if (part.size() > 0) {
    part.first_t_s = part.stamp(0);
    part.last_t_s = part.stamp(part.size() - 1);
  }
  return part;
}

// Pools blocks' NEES and their time inside the ellipse (weighted by samples).
struct Pool {
  std::vector<double> nees;
  std::size_t degenerate = 0;
  double in_95_weighted = 0.0, squared_error_sum = 0.0;
  std::size_t samples = 0;

  void add(const EstimateResult& estimate) {
    for (double x : estimate.nees) {
      if (std::isfinite(x)) {
        nees.push_back(x);
      } else {
        ++degenerate;
      }
    }
    const std::size_t n = estimate.nees.size();
    in_95_weighted += estimate.metrics.in_95_ellipse_fraction * static_cast<double>(n);
    squared_error_sum += estimate.metrics.ate_rmse_m * estimate.metrics.ate_rmse_m * static_cast<double>(n);
    samples += n;
  }

  FitConsistency consistency() {
    FitConsistency c;
    c.checked = samples > 0;
    if (!c.checked) {
      c.not_checked_because = "no sample of the replay had a truth to score against";
      return c;
    }
    c.samples = samples;
    c.degenerate = degenerate;
    const double low = chi_square_quantile(0.025, 3.0), high = chi_square_quantile(0.975, 3.0);
    double sum = 0.0, below = 0.0, above = static_cast<double>(degenerate);
    for (double x : nees) {
      sum += x;
      below += x < low;
      above += x > high;
    }
    const double all = static_cast<double>(samples);
    c.below_band = below / all;
    c.above_band = above / all;
    c.in_band = 1.0 - c.below_band - c.above_band;
    if (!nees.empty()) {
      c.nees_mean = sum / static_cast<double>(nees.size());
      std::nth_element(nees.begin(), nees.begin() + static_cast<long>(nees.size() / 2), nees.end());
      c.nees_median = nees[nees.size() / 2];
    }
    c.in_95_fraction = in_95_weighted / all;
    c.ate_m = std::sqrt(squared_error_sum / all);
    return c;
  }
};

// The blocks' time spans: k equal ones over the windows' span, or its two halves.
std::vector<std::pair<double, double>> blocks_of(const std::vector<MotionWindow>& windows, FitValidation scheme, int folds) {
  const double t0 = windows.front().start_t_s, t1 = windows.back().end_t_s;
  const int k = scheme == FitValidation::kFirstHalf ? 2 : folds;
  std::vector<std::pair<double, double>> blocks;
  for (int b = 0; b < k; ++b) blocks.push_back({t0 + (t1 - t0) * b / k, b + 1 == k ? t1 : t0 + (t1 - t0) * (b + 1) / k});
  if (scheme == FitValidation::kFirstHalf) blocks.erase(blocks.begin());  // only the second half is held out
  return blocks;
}

}  // namespace

std::string HeldOutCheck::scheme_text() const {
  if (scheme == FitValidation::kFirstHalf) return "fitted on the first half, checked on the second";
  if (scheme == FitValidation::kKFold) return std::to_string(folds) + "-fold by time";
  return "not validated";
}

ReplayConfig gaussian_check_config(const ReplayConfig& config, const ErrorModelFit& fit, double truth_time_offset_s) {
  ReplayConfig check = config;
  check.truth_time_offset_s = truth_time_offset_s;
  EstimatorConfig gaussian;
  gaussian.name = "gaussian_fitted";
  gaussian.type = &gaussian_estimator_type();
  gaussian.settings = GaussianTypeSettings{fit.correction(), fit.model(), std::nullopt};
  check.setup.estimators = {gaussian};
  check.setup.expectations.clear();
  check.setup.snapshots.clear();
  check.sonar_file.clear();
  check.sonar_bag.clear();
  check.laser_file.clear();
  check.laser_bag.clear();
  check.setup.sonar.enabled = false;
  return check;
}

FitConsistency consistency_over(const ReplayConfig& check, ReplayLogs logs) {
  Pool pool;
  try {
    pool.add(replay_log(check, std::move(logs)).estimates.at(0));
  } catch (const ConfigError& e) {
    FitConsistency c;
    c.not_checked_because = e.message();  // the truth does not cover the log's start, and no start is given
    return c;
  }
  return pool.consistency();
}

HeldOutCheck validate_out_of_sample(const ReplayConfig& config, const ReplayLogs& logs, double truth_time_offset_s,
                                    const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options,
                                    FitValidation scheme, int folds) {
  HeldOutCheck check;
  check.scheme = scheme;
  if (scheme == FitValidation::kNone || windows.empty()) return check;
  if (scheme == FitValidation::kKFold && (folds < kFewestFolds || folds > kMostFolds)) {
    throw std::invalid_argument("--validate kfold:" + std::to_string(folds) + ": the folds must number 2 to 20");
  }
  const std::vector<std::pair<double, double>> blocks = blocks_of(windows, scheme, folds);
  check.folds = static_cast<int>(blocks.size());
  Pool pool;
  std::string skipped;
  for (const auto& [b0, b1] : blocks) {
    std::vector<MotionWindow> outside;
    for (const MotionWindow& w : windows) {
      if (w.end_t_s <= b0 || w.start_t_s >= b1) outside.push_back(w);
    }
    if (scheme == FitValidation::kFirstHalf) {  // the first half only, not what follows the held-out half
      outside.erase(std::remove_if(outside.begin(), outside.end(), [&](const MotionWindow& w) { return w.start_t_s >= b1; }),
                    outside.end());
    }
    ErrorModelFit fit;
    try {
      fit = fit_error_model(outside, options);
    } catch (const std::invalid_argument& e) {
      skipped = e.what();
      continue;
    }
    if (!fit.complete()) {
      skipped = fit.range_fitted ? fit.heading_not_fitted_because : fit.range_not_fitted_because;
      continue;
    }
    ReplayConfig replay = gaussian_check_config(config, fit, truth_time_offset_s);
    replay.start_given = false;  // each block from the truth at its start
    replay.end_s.reset();
    ReplayLogs part;
    part.odometry = odometry_between(logs.odometry, b0, b1);
    if (part.odometry.size() < 2) continue;
    part.truth = logs.truth;
    try {
      pool.add(replay_log(replay, std::move(part)).estimates.at(0));
    } catch (const ConfigError& e) {
      skipped = e.message();
      continue;
    }
    ++check.folds_checked;
  }
  check.pooled = pool.consistency();
  if (!check.pooled.checked) {
    check.fails_because = "no block could be checked" + (skipped.empty() ? std::string() : ": " + skipped);
    return check;
  }
  char text[300];
  if (check.pooled.above_band > kHeldOutMostAboveBand) {
    std::snprintf(text, sizeof text, "%.1f%% of the held-out samples lie above the χ² band (at most %.0f%%; 2.5%% when consistent)",
                  100.0 * check.pooled.above_band, 100.0 * kHeldOutMostAboveBand);
    check.fails_because = text;
  } else if (check.pooled.in_95_fraction < kHeldOutLeastInEllipse) {
    std::snprintf(text, sizeof text, "the truth lies inside the 95%% ellipse %.1f%% of the held-out time (at least %.0f%%)",
                  100.0 * check.pooled.in_95_fraction, 100.0 * kHeldOutLeastInEllipse);
    check.fails_because = text;
  }
  check.holds = check.fails_because.empty();
  return check;
}

}  // namespace driftlab
