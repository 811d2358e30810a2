// SPDX-License-Identifier: Apache-2.0
// `driftlab fit`: the odometry error model of a robot from its log with
// ground truth (a replay config with `truth:`). The log is cut into windows
// of window_s (from one odometry stamp to the first at or after window_s
// later, where the truth covers both ends); estimators/error_model_fit.h
// fits the model over them. A window's distance travelled and amount turned
// are Σ|Δs| and Σ|Δθ| of its odometry samples, as Eq 1-8 has them. (Not the
// window's net turn: on a straight run the controller steers against the
// odometry's heading noise, so the net turn, the odometry's or the truth's,
// grows with the very error being measured, and biased kθ up by 20% here.)
//
// What real logs need, and the report says:
//   - a window that spans a gap the velocities were not integrated across
//     holds motion nobody measured: it is left out and counted;
//   - odometry and truth are rarely on one clock: the offset between them is
//     estimated from the turn rates (the lag that best matches the truth's
//     turn rate to the odometry's, searched within ±2 s on a grid of the
//     logs' step, refined between grid points), with a 95% interval from its
//     spread over ten stretches of the log (Student t); applied when asked;
//   - the normalized residuals' spread and tails, and a robust fit (3σ
//     trimming, estimators/error_model_fit.h) when asked;
//   - the constants at half, twice and four times the window: if the model
//     holds they agree (their 95% intervals share a value);
//   - the constants' 95% intervals come from a block bootstrap over time
//     (estimators/error_model_bootstrap.h): consecutive windows err together;
//   - the Gaussian pose with the fitted model replays the log: its mean and
//     median NEES and the shares of samples inside, below and above the 3-dof
//     χ² band (2.5% to 97.5%), and its time inside the 95% ellipse; and the
//     same on blocks of the log the fit did not see (sim/logs/fit_validation.h),
//     whose verdict the block to paste carries.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "estimators/error_model_bootstrap.h"
#include "estimators/error_model_fit.h"
#include "sim/logs/fit_validation.h"
#include "sim/logs/log_replay.h"

namespace driftlab {

// How far `fit --time-offset auto` looks either way.
constexpr double kTimeOffsetSearch_s = 2.0;

struct OdometryFitSettings {
  double window_s = 1.0;
  bool systematic = false;  // also fit distance_scale, turn_scale and drift_rad_per_m
  bool robust = false;      // 3σ trimming
  // The truth's clock minus the odometry's, applied before fitting: none
  // (the config's truth.time_offset_s), a value, or the estimate.
  std::optional<double> time_offset_s;
  bool time_offset_auto = false;
  // The held-out check (sim/logs/fit_validation.h): k-fold by time by default.
  FitValidation validation = FitValidation::kKFold;
  int folds = 5;
  int bootstrap_replicates = 200;  // of the intervals' block bootstrap (estimators/error_model_bootstrap.h)
};

struct TimeOffsetEstimate {
  bool estimated = false;
  std::string why_not;  // when not estimated
  double value_s = 0.0, low_s = 0.0, high_s = 0.0;
  std::size_t stretches = 0;  // of the log, for the interval
};

// The constants at another window length.
struct WindowLengthFit {
  double window_s = 0.0;
  std::size_t windows = 0;
  ErrorModelFit fit;
};

// A velocity log's gaps (odometry_log.h): bridged, and longer than max_gap_s.
struct OdometryGaps {
  std::size_t bridged = 0;
  double bridged_s = 0.0;
  IncrementVariance added;  // summed over the bridged gaps
  std::size_t unintegrated = 0;
  double threshold_s = 0.0;
};

struct OdometryFitReport {
  OdometryGaps gaps;
  std::size_t windows = 0;
  std::size_t windows_across_gaps = 0;  // left out
  double window_s = 0.0;
  ErrorModelFit fit;
  TimeOffsetEstimate time_offset;  // estimated on the log as read (before any offset is applied)
  double applied_time_offset_s = 0.0;
  std::vector<WindowLengthFit> window_lengths;  // this window, then ½, 2 and 4 times it where they have windows
  bool window_lengths_agree = true;
  std::string window_lengths_differ;  // which constants differ, when they do
  BlockBootstrap bootstrap;  // where the intervals come from
  // The Gaussian pose with the fit, over the log it was fitted on (not run when the heading was not fitted).
  FitConsistency in_sample;
  // The same on data the fit did not see; and, for heavy-tailed residuals, the robust fit's.
  HeldOutCheck held_out;
  bool robust_held_out_checked = false;
  HeldOutCheck robust_held_out;
  // The readable report (SI and the notes' units, intervals, consistency).
  std::string report(const std::string& config_file) const;
  // A block to paste under a gaussian or samples estimator of a scenario or
  // replay config: error_model (and correction when fitted); a comment
  // instead when the heading could not be fitted.
  std::string yaml_block(const std::string& config_file) const;
};

// The windows of a log (exposed for tests), and how many were left out for a gap.
std::vector<MotionWindow> motion_windows(const ReplayConfig& config, double window_s, std::size_t* across_gaps = nullptr);

// The truth's clock minus the odometry's, from the turn rates of a log.
TimeOffsetEstimate estimate_time_offset(const ReplayConfig& config);

// The windows' normalized residuals under the report's fit, as CSV
// (kind,z,travelled_m,turned_rad; kind range or heading), for plots.
std::string fit_residuals_csv(const ReplayConfig& config, const OdometryFitSettings& settings, const OdometryFitReport& report);

// Throws ConfigError when the config has no truth or a log is malformed, and
// std::invalid_argument when the log has too few usable windows.
OdometryFitReport fit_odometry_log(const ReplayConfig& config, const OdometryFitSettings& settings);

}  // namespace driftlab
