// SPDX-License-Identifier: Apache-2.0
// `driftlab fit`: the odometry error model of a robot from its log with
// ground truth (a replay config with `truth:`). The log is cut into windows
// of window_s (from one odometry stamp to the first at or after window_s
// later, where the truth covers both ends); estimators/error_model_fit.h
// fits the model over them. A window's distance travelled and amount turned
// are Σ|Δs| and Σ|Δθ| of its odometry samples, as Eq 1-8 has them. (Not the
// window's net turn: on a straight run the controller steers against the
// odometry's heading noise, so the net turn, the odometry's or the truth's,
// grows with the very error being measured, and biased kθ up by 20% here.) The Gaussian pose with the fitted model then
// replays the same log, and its NEES and time inside the 95% ellipse say
// whether the fit is consistent.
#pragma once

#include <string>
#include <vector>

#include "estimators/error_model_fit.h"
#include "sim/logs/log_replay.h"

namespace driftlab {

struct OdometryFitSettings {
  double window_s = 1.0;
  bool systematic = false;  // also fit distance_scale, turn_scale and drift_rad_per_m
};

struct OdometryFitReport {
  std::size_t windows = 0;
  double window_s = 0.0;
  ErrorModelFit fit;
  double gaussian_nees_mean = 0.0;      // the Gaussian pose with the fit, over the log
  double gaussian_in_95_fraction = 0.0;
  double gaussian_ate_m = 0.0;
  // The readable report (SI and the notes' units, intervals, consistency).
  std::string report(const std::string& config_file) const;
  // A block to paste under a gaussian or samples estimator of a scenario or
  // replay config: error_model (and correction when fitted).
  std::string yaml_block(const std::string& config_file) const;
};

// The windows of a log (exposed for tests).
std::vector<MotionWindow> motion_windows(const ReplayConfig& config, double window_s);

// Throws ConfigError when the config has no truth or a log is malformed, and
// std::invalid_argument when the log has too few usable windows.
OdometryFitReport fit_odometry_log(const ReplayConfig& config, const OdometryFitSettings& settings);

}  // namespace driftlab
