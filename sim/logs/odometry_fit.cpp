// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/odometry_fit.h"

#include <cmath>
#include <cstdio>

#include "estimators/dead_reckoning.h"
#include "sim/config/config_error.h"

namespace driftlab {

std::vector<MotionWindow> motion_windows(const ReplayConfig& config, double window_s) {
  if (!config.has_truth()) throw ConfigError({config.setup.source_file, 0, 0}, "truth: is needed to fit odometry against");
  const ReplayLogs logs = read_replay_logs(config, false);
  const OdometryLog& log = logs.odometry;
  const Trajectory& truth = logs.truth;
  const DiffDriveGeometry geometry = config.setup.odometry_geometry();
  // The raw increments (no correction), each ending at its stamp.
  std::vector<TimedIncrement> steps;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log.format == OdometryLogFormat::kTicks) {
      steps.push_back({log.ticks[i].t_s, i == 0 ? OdometryIncrement{} : wheel_increment(geometry, log.ticks[i - 1], log.ticks[i])});
    } else {
      steps.push_back(log.increments[i]);
    }
  }
  std::vector<MotionWindow> windows;
  std::size_t start = 0;
  while (start < steps.size()) {
    Pose2 truth_start;
    if (!interpolate_truth(truth, steps[start].t_s, config.truth_max_gap_s, &truth_start)) {
      ++start;
      continue;
    }
    MotionWindow w;
    Pose2 odometry;  // in the window's start frame
    std::size_t end = start + 1;
    for (; end < steps.size(); ++end) {
      const OdometryIncrement& d = steps[end].increment;
      odometry = integrate_increment(odometry, d.delta_s_m, d.delta_theta_rad, OdometryIntegration::kArc);
      w.travelled_m += std::abs(d.delta_s_m);
      w.turned_rad += std::abs(d.delta_theta_rad);
      w.signed_travel_m += d.delta_s_m;
      w.odometry_turn_rad += d.delta_theta_rad;
      if (steps[end].t_s >= steps[start].t_s + window_s) break;
    }
    if (end == steps.size()) break;
    Pose2 truth_end;
    if (interpolate_truth(truth, steps[end].t_s, config.truth_max_gap_s, &truth_end)) {
      const Pose2 relative = truth_start.between(truth_end);
      // Chords, signed by the odometry's direction of travel.
      const double sign = w.signed_travel_m < 0.0 ? -1.0 : 1.0;
      w.odometry_distance_m = sign * std::hypot(odometry.x_m, odometry.y_m);
      w.true_distance_m = sign * std::hypot(relative.x_m, relative.y_m);
      w.true_turn_rad = relative.theta_rad;
      windows.push_back(w);
    }
    start = end;
  }
  return windows;
}

OdometryFitReport fit_odometry_log(const ReplayConfig& config, const OdometryFitSettings& settings) {
  OdometryFitReport report;
  const std::vector<MotionWindow> windows = motion_windows(config, settings.window_s);
  report.windows = windows.size();
  report.window_s = settings.window_s;
  ErrorModelFitOptions options;
  options.systematic = settings.systematic;
  report.fit = fit_error_model(windows, options);
  // The Gaussian pose with the fitted model, over the same log.
  ReplayConfig check = config;
  EstimatorConfig gaussian;
  gaussian.name = "gaussian_fitted";
  gaussian.type = EstimatorConfig::Type::kGaussian;
  gaussian.error_model = report.fit.model();
  gaussian.correction = report.fit.correction();
  check.setup.estimators = {gaussian};
  check.setup.expectations.clear();
  check.setup.snapshots.clear();
  check.sonar_file.clear();
  check.sonar_bag.clear();
  check.setup.sonar.enabled = false;
  const RunResult result = replay_log(check);
  const TrajectoryMetrics& m = result.estimates.at(0).metrics;
  report.gaussian_nees_mean = m.nees_mean;
  report.gaussian_in_95_fraction = m.in_95_ellipse_fraction;
  report.gaussian_ate_m = m.ate_rmse_m;
  return report;
}

std::string OdometryFitReport::report(const std::string& config_file) const {
  std::string out;
  char line[400];
  std::snprintf(line, sizeof line, "driftlab fit: %s: %zu windows of %.2f s (%zu straight ones for kR, %zu moving for kθ and kD)\n",
                config_file.c_str(), windows, window_s, fit.range_windows, fit.heading_windows);
  out += line;
  const auto row = [&](const char* name, const FittedParameter& p, const char* unit, double to_seed, const char* seed_unit) {
    std::snprintf(line, sizeof line, "  %-22s %12.6g %-9s [%.6g, %.6g]   = %.6g %s [%.6g, %.6g]\n", name, p.value, unit, p.low,
                  p.high, p.value * to_seed, seed_unit, p.low * to_seed, p.high * to_seed);
    out += line;
  };
  const double deg = 180.0 / M_PI;
  row("kR (range)", fit.k_range_m2_per_m, "m²/m", 1e6, "mm²/m");
  row("kθ (turn)", fit.k_turn_rad2_per_rad, "rad²/rad", deg, "deg²/deg");
  row("kD (drift)", fit.k_drift_rad2_per_m, "rad²/m", deg * deg, "deg²/m");
  if (fit.systematic) {
    const auto scale = [&](const char* name, const FittedParameter& p, const char* unit) {
      std::snprintf(line, sizeof line, "  %-22s %12.8g %-9s [%.8g, %.8g]\n", name, p.value, unit, p.low, p.high);
      out += line;
    };
    scale("distance_scale", fit.distance_scale, "");
    scale("turn_scale", fit.turn_scale, "");
    scale("drift_rad_per_m", fit.drift_rad_per_m, "rad/m");
  }
  std::snprintf(line, sizeof line,
                "  (95%% intervals: kR chi-square, the rest from the Fisher information; %d rounds of the alternating fit)\n"
                "the Gaussian pose with this model over the log: mean NEES %.3f (3 when consistent), inside its 95%% "
                "ellipse %.1f%% of the time, ATE %.4f m\n",
                fit.iterations, gaussian_nees_mean, 100.0 * gaussian_in_95_fraction, gaussian_ate_m);
  out += line;
  return out;
}

std::string OdometryFitReport::yaml_block(const std::string& config_file) const {
  char text[600];
  std::snprintf(text, sizeof text,
                "# driftlab fit %s: %zu windows of %.2f s; put under a gaussian or samples estimator\n"
                "error_model: {k_range_m2_per_m: %.6g, k_turn_rad2_per_rad: %.6g, k_drift_rad2_per_m: %.6g}\n",
                config_file.c_str(), windows, window_s, fit.k_range_m2_per_m.value, fit.k_turn_rad2_per_rad.value,
                fit.k_drift_rad2_per_m.value);
  std::string block = text;
  if (fit.systematic) {
    std::snprintf(text, sizeof text, "correction: {distance_scale: %.9g, turn_scale: %.9g, drift_rad_per_m: %.6g}\n",
                  fit.distance_scale.value, fit.turn_scale.value, fit.drift_rad_per_m.value);
    block += text;
  }
  return block;
}

}  // namespace driftlab
