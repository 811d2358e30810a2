// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/odometry_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "estimators/dead_reckoning.h"
#include "estimators/statistics.h"
#include "sim/config/config_error.h"

namespace driftlab {

namespace {

// A log as the fit reads it: raw increments (no correction), each ending at
// its stamp, which ones crossed a gap (unintegrated, or bridged: motion
// nobody measured either way), and the truth.
struct FitInput {
  std::vector<TimedIncrement> steps;
  std::vector<bool> unmeasured;
  Trajectory truth;
  double truth_max_gap_s = 1.0;
  ReplayLogs logs;  // as read, the truth on its own clock: the fit's check replays them
};

FitInput fit_input(const ReplayConfig& config) {
  if (!config.has_truth()) throw ConfigError({config.setup.source_file, 0, 0}, "truth: is needed to fit odometry against");
  ReplayConfig unshifted = config;
  unshifted.truth_time_offset_s = 0.0;
  FitInput in;
  in.logs = read_replay_logs(unshifted, false);
  const ReplayLogs& logs = in.logs;
  const OdometryLog& log = logs.odometry;
  const DiffDriveGeometry geometry = config.setup.odometry_geometry();
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log.format == OdometryLogFormat::kTicks) {
      in.steps.push_back({log.ticks[i].t_s, i == 0 ? OdometryIncrement{} : wheel_increment(geometry, log.ticks[i - 1], log.ticks[i])});
    } else {
      in.steps.push_back(log.increments[i]);
    }
  }
  in.unmeasured.assign(in.steps.size(), false);
  for (std::size_t i : log.unintegrated) in.unmeasured[i] = true;
  for (std::size_t i : log.bridged) in.unmeasured[i] = true;
  in.truth = logs.truth;
  apply_truth_time_offset(config.truth_time_offset_s, &in.truth);
  in.truth_max_gap_s = config.truth_max_gap_s;
  return in;
}

std::vector<MotionWindow> cut_windows(const FitInput& in, double window_s, std::size_t* across_gaps) {
  const std::vector<TimedIncrement>& steps = in.steps;
  std::vector<MotionWindow> windows;
  std::size_t gapped = 0;
  std::size_t start = 0;
  while (start < steps.size()) {
    Pose2 truth_start;
    if (!interpolate_truth(in.truth, steps[start].t_s, in.truth_max_gap_s, &truth_start)) {
      ++start;
      continue;
    }
    MotionWindow w;
    Pose2 odometry;  // in the window's start frame
    bool gap = false;
    std::size_t end = start + 1;
    for (; end < steps.size(); ++end) {
      const OdometryIncrement& d = steps[end].increment;
      gap = gap || in.unmeasured[end];
      odometry = integrate_increment(odometry, d.delta_s_m, d.delta_theta_rad, OdometryIntegration::kArc);
      w.travelled_m += std::abs(d.delta_s_m);
      w.turned_rad += std::abs(d.delta_theta_rad);
      w.signed_travel_m += d.delta_s_m;
      w.odometry_turn_rad += d.delta_theta_rad;
      if (steps[end].t_s >= steps[start].t_s + window_s) break;
    }
    if (end == steps.size()) break;
    Pose2 truth_end;
    if (gap) {
      ++gapped;  // the robot moved there, and nobody measured how
    } else if (interpolate_truth(in.truth, steps[end].t_s, in.truth_max_gap_s, &truth_end)) {
      const Pose2 relative = truth_start.between(truth_end);
      // Chords, signed by the odometry's direction of travel.
      const double sign = w.signed_travel_m < 0.0 ? -1.0 : 1.0;
      w.odometry_distance_m = sign * std::hypot(odometry.x_m, odometry.y_m);
      w.true_distance_m = sign * std::hypot(relative.x_m, relative.y_m);
      w.true_turn_rad = relative.theta_rad;
      w.start_t_s = steps[start].t_s;
      w.end_t_s = steps[end].t_s;
      windows.push_back(w);
    }
    start = end;
  }
  if (across_gaps) *across_gaps = gapped;
  return windows;
}

// The least turning (Σω²·Δt, rad²/s) a log or a stretch of it needs for a clock offset: a turn of
// about a quarter of a radian a second, for a few seconds.
constexpr double kLeastTurning = 0.2;

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Linear interpolation of y over increasing x at u, moving `at` forward (u increasing).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double u, std::size_t* at) {
  while (*at + 2 < x.size() && x[*at + 1] <= u) ++*at;
  const std::size_t i = *at;
  if (u <= x[i]) return y[i];
  if (u >= x[i + 1]) return y[i + 1];
  return y[i] + (y[i + 1] - y[i]) * (u - x[i]) / (x[i + 1] - x[i]);
}

// The lag (grid steps, refined between them) of the largest correlation
// between the truth's and the odometry's turn rates over grid points [from,
// to) (a correlation, not a difference: a turn scale that is not 1 must not
// pull the lag); NaN when it lies on the edge of the search, or the stretch
// turns too little to say.
double best_lag(const std::vector<double>& odometry_rate, const std::vector<char>& odometry_valid,
                const std::vector<double>& truth_rate, const std::vector<char>& truth_valid, long lags, std::size_t from,
                std::size_t to, double h) {
  double turning = 0.0;
  for (std::size_t k = from; k < to; ++k) turning += odometry_valid[k] ? odometry_rate[k] * odometry_rate[k] * h : 0.0;
  if (turning < kLeastTurning) return std::nan("");
  // The correlation at a lag of `lag` grid steps, the truth's rates interpolated between grid points.
  const auto correlation_at = [&](double lag) {
    const double whole = std::floor(lag), f = lag - whole;
    double ot = 0.0, oo = 0.0, tt = 0.0;
    for (std::size_t k = from; k < to; ++k) {
      const long m = static_cast<long>(k) + lags + static_cast<long>(whole);  // truth grid is offset by `lags`
      if (m < 0 || m + 1 >= static_cast<long>(truth_rate.size())) continue;
      const auto i = static_cast<std::size_t>(m);
      if (!odometry_valid[k] || !truth_valid[i] || !truth_valid[i + 1]) continue;
      const double truth = (1.0 - f) * truth_rate[i] + f * truth_rate[i + 1];
      ot += truth * odometry_rate[k];
      oo += odometry_rate[k] * odometry_rate[k];
      tt += truth * truth;
    }
    return oo > 0.0 && tt > 0.0 ? ot / std::sqrt(oo * tt) : -2.0;
  };
  long best = -lags;
  double best_value = -2.0;
  for (long j = -lags; j <= lags; ++j) {
    const double c = correlation_at(static_cast<double>(j));
    if (c > best_value) best_value = c, best = j;
  }
  if (best_value <= 0.0 || best == -lags || best == lags) return std::nan("");
  // Between the grid points either side, by golden section on the interpolated correlation.
  double a = static_cast<double>(best - 1), b = static_cast<double>(best + 1);
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = correlation_at(x1), f2 = correlation_at(x2);
  for (int i = 0; i < 40 && b - a > 1e-4; ++i) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + ratio * (b - a), f2 = correlation_at(x2);
    } else {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - ratio * (b - a), f1 = correlation_at(x1);
    }
  }
  return 0.5 * (a + b);
}

// Long: one estimate in stages (cumulative headings, turn rates on a grid,
// the cross-correlation's peak, its interval from ten stretches).
TimeOffsetEstimate offset_of(const FitInput& in) {
  TimeOffsetEstimate out;
  if (in.steps.size() < 3 || in.truth.size() < 3) {
    out.why_not = "too few samples";
    return out;
  }
  if (truth_heading_follows_odometry(cut_windows(in, 1.0, nullptr))) {
    out.why_not = "the truth's heading is the odometry's own (see kθ and kD below), so its turn rate is the odometry's "
                  "and cannot tell the clocks apart";
    return out;
  }
  // Cumulative headings: the odometry's, and the truth's unwrapped.
  std::vector<double> to, ho, tt, ht;
  double heading = 0.0;
  for (const TimedIncrement& s : in.steps) {
    heading += s.increment.delta_theta_rad;
    to.push_back(s.t_s);
    ho.push_back(heading);
  }
  heading = in.truth.front().pose.theta_rad;
  for (std::size_t i = 0; i < in.truth.size(); ++i) {
    if (i > 0) heading += wrap_angle(in.truth[i].pose.theta_rad - in.truth[i - 1].pose.theta_rad);
    tt.push_back(in.truth[i].t_s);
    ht.push_back(heading);
  }
  const double h = std::max({median_step(to), median_step(tt), 1e-3});
  const long lags = static_cast<long>(std::ceil(kTimeOffsetSearch_s / h));
  const double start = std::max(to.front(), tt.front() + kTimeOffsetSearch_s + h);
  const double stop = std::min(to.back(), tt.back() - kTimeOffsetSearch_s - h) - h;
  if (!(stop > start + 40.0 * h)) {
    out.why_not = "the odometry and the truth overlap too little for a search of ±2 s";
    return out;
  }
  const std::size_t grid = static_cast<std::size_t>((stop - start) / h);
  if (grid > 50'000'000) {
    out.why_not = "the log is too long for the search";
    return out;
  }
  // Turn rates over each grid step, and whether they were measured there.
  std::vector<double> odometry_rate(grid), truth_rate(grid + static_cast<std::size_t>(2 * lags + 1));
  std::vector<char> odometry_valid(grid, 1), truth_valid(truth_rate.size(), 1);
  std::size_t at = 0, gap_at = 0;
  std::vector<std::size_t> gaps;
  for (std::size_t i = 0; i < in.unmeasured.size(); ++i) {
    if (in.unmeasured[i]) gaps.push_back(i);
  }
  double previous = interpolate(to, ho, start, &at);
  double turning = 0.0;  // Σω²·Δt
  for (std::size_t k = 0; k < grid; ++k) {
    const double t = start + static_cast<double>(k + 1) * h;
    const double next = interpolate(to, ho, t, &at);
    odometry_rate[k] = (next - previous) / h;
    previous = next;
    while (gap_at < gaps.size() && to[gaps[gap_at]] < t - h) ++gap_at;
    if (gap_at < gaps.size() && to[gaps[gap_at] - 1] < t) odometry_valid[k] = 0;  // an unmeasured step reaches here
    if (odometry_valid[k]) turning += odometry_rate[k] * odometry_rate[k] * h;
  }
  at = 0;
  const double truth_start = start - static_cast<double>(lags) * h;
  previous = interpolate(tt, ht, truth_start, &at);
  for (std::size_t m = 0; m < truth_rate.size(); ++m) {
    const double t = truth_start + static_cast<double>(m + 1) * h;
    const double next = interpolate(tt, ht, t, &at);
    truth_rate[m] = (next - previous) / h;
    previous = next;
    truth_valid[m] = tt[at + 1] - tt[at] <= in.truth_max_gap_s;
  }
  if (turning < kLeastTurning) {
    out.why_not = "the log turns too little to tell the clocks apart";
    return out;
  }
  const double whole = best_lag(odometry_rate, odometry_valid, truth_rate, truth_valid, lags, 0, grid, h);
  if (std::isnan(whole)) {
    out.why_not = "the best match lies at the edge of the ±2 s search";
    return out;
  }
  // The interval from ten stretches' estimates.
  std::vector<double> parts;
  for (int p = 0; p < 10; ++p) {
    const double lag = best_lag(odometry_rate, odometry_valid, truth_rate, truth_valid, lags, grid * p / 10, grid * (p + 1) / 10, h);
    if (!std::isnan(lag)) parts.push_back(lag * h);
  }
  if (parts.size() < 3) {
    out.why_not = "fewer than three stretches of the log turn enough for an interval";
    return out;
  }
  double mean = 0.0, square = 0.0;
  for (double x : parts) mean += x / static_cast<double>(parts.size());
  for (double x : parts) square += (x - mean) * (x - mean);
  const double k = static_cast<double>(parts.size());
  const double half = student_t_quantile(0.975, k - 1.0) * std::sqrt(square / (k - 1.0) / k);
  out.estimated = true;
  out.value_s = whole * h;
  out.low_s = out.value_s - half;
  out.high_s = out.value_s + half;
  out.stretches = parts.size();
  return out;
}

ErrorModelFitOptions options_of(const OdometryFitSettings& settings) {
  ErrorModelFitOptions options;
  options.systematic = settings.systematic;
  options.robust = settings.robust;
  return options;
}

// The first constant whose intervals at the window lengths share no value, or "".
std::string lengths_differ(const std::vector<WindowLengthFit>& fits) {
  const auto check = [&](const char* name, FittedParameter ErrorModelFit::*member) -> std::string {
    double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
    for (const WindowLengthFit& f : fits) {
      const FittedParameter& p = f.fit.*member;
      if (std::isnan(p.value)) return "";
      low = std::max(low, p.low);
      high = std::min(high, p.high);
    }
    if (low <= high) return "";
    std::string text = std::string(name) + ":";
    for (const WindowLengthFit& f : fits) {
      char part[64];
      std::snprintf(part, sizeof part, " %.3g at %.3g s", (f.fit.*member).value, f.window_s);
      text += part;
    }
    return text;
  };
  for (const auto& [name, member] : {std::pair{"kR", &ErrorModelFit::k_range_m2_per_m},
                                     std::pair{"kθ", &ErrorModelFit::k_turn_rad2_per_rad},
                                     std::pair{"kD", &ErrorModelFit::k_drift_rad2_per_m}}) {
    const std::string differs = check(name, member);
    if (!differs.empty()) return differs;
  }
  return "";
}

// The report's lines on a velocity log's gaps: those bridged, and the breaks.
std::string gap_lines(const OdometryGaps& gaps) {
  std::string out;
  char line[320];
  if (gaps.bridged > 0) {
    std::snprintf(line, sizeof line,
                  "gaps: %zu in the velocities (steps over %.3g s) bridged, %.3g s in all, adding σ %.3g m and %.3g rad "
                  "(their variances summed) to the replays\n",
                  gaps.bridged, gaps.threshold_s, gaps.bridged_s, std::sqrt(gaps.added.s_m2), std::sqrt(gaps.added.theta_rad2));
    out += line;
  }
  if (gaps.unintegrated > 0) {
    std::snprintf(line, sizeof line, "gaps: %zu in the velocities longer than max_gap_s, not integrated (each a break)\n",
                  gaps.unintegrated);
    out += line;
  }
  return out;
}

}  // namespace

std::vector<MotionWindow> motion_windows(const ReplayConfig& config, double window_s, std::size_t* across_gaps) {
  return cut_windows(fit_input(config), window_s, across_gaps);
}

TimeOffsetEstimate estimate_time_offset(const ReplayConfig& config) {
  TimeOffsetEstimate estimate = offset_of(fit_input(config));
  if (estimate.estimated) {  // counted from the odometry's own clock
    estimate.value_s += config.truth_time_offset_s;
    estimate.low_s += config.truth_time_offset_s;
    estimate.high_s += config.truth_time_offset_s;
  }
  return estimate;
}

// Long: the fit in its order (the logs, the clock offset, the windows, the
// fit at three window lengths, the check replay), each step's result kept in the report.
OdometryFitReport fit_odometry_log(const ReplayConfig& config, const OdometryFitSettings& settings) {
  OdometryFitReport report;
  FitInput in = fit_input(config);
  const OdometryLog& log = in.logs.odometry;
  report.gaps = {log.bridged.size(), log.bridged_s, log.bridged_variance, log.unintegrated.size(), log.gap_threshold_s};
  report.time_offset = offset_of(in);
  if (report.time_offset.estimated) {
    for (double* x : {&report.time_offset.value_s, &report.time_offset.low_s, &report.time_offset.high_s}) {
      *x += config.truth_time_offset_s;
    }
  }
  report.applied_time_offset_s = config.truth_time_offset_s;
  if (settings.time_offset_auto) {
    if (!report.time_offset.estimated) {
      throw std::invalid_argument("--time-offset auto: the offset could not be estimated: " + report.time_offset.why_not);
    }
    report.applied_time_offset_s = report.time_offset.value_s;
  } else if (settings.time_offset_s) {
    report.applied_time_offset_s = *settings.time_offset_s;
  }
  for (TimedPose& pose : in.truth) pose.t_s -= report.applied_time_offset_s - config.truth_time_offset_s;

  const ErrorModelFitOptions options = options_of(settings);
  const std::vector<MotionWindow> windows = cut_windows(in, settings.window_s, &report.windows_across_gaps);
  report.windows = windows.size();
  report.window_s = settings.window_s;
  report.fit = fit_error_model(windows, options);
  report.bootstrap = bootstrap_intervals(windows, options, &report.fit, {settings.bootstrap_replicates, 0});
  report.window_lengths.push_back({settings.window_s, windows.size(), report.fit});
  for (double factor : {0.5, 2.0, 4.0}) {
    const std::vector<MotionWindow> other = cut_windows(in, factor * settings.window_s, nullptr);
    try {
      ErrorModelFit at_length = fit_error_model(other, options);
      bootstrap_intervals(other, options, &at_length, {settings.bootstrap_replicates, 0});
      report.window_lengths.push_back({factor * settings.window_s, other.size(), at_length});
    } catch (const std::invalid_argument&) {
      // Too few windows at this length: it says nothing.
    }
  }
  report.window_lengths_differ = lengths_differ(report.window_lengths);
  report.window_lengths_agree = report.window_lengths_differ.empty();
  if (!report.fit.complete()) {
    report.in_sample.not_checked_because = "it needs kR, kθ and kD";
    return report;
  }

  // The Gaussian pose with the fitted model, over the same log, then over blocks the fit did not see.
  ReplayLogs logs = std::move(in.logs);  // the fit's, read once
  apply_truth_time_offset(report.applied_time_offset_s, &logs.truth);
  report.in_sample = consistency_over(gaussian_check_config(config, report.fit, report.applied_time_offset_s), logs);
  report.held_out = validate_out_of_sample(config, logs, report.applied_time_offset_s, windows, options, settings.validation,
                                           settings.folds);
  // Heavy tails: the robust fit is worth suggesting only if it predicts new data better.
  const bool heavy = std::max(report.fit.range_spread.excess_kurtosis, report.fit.heading_spread.excess_kurtosis) > 3.0;
  if (heavy && !settings.robust && settings.validation != FitValidation::kNone) {
    ErrorModelFitOptions robust = options;
    robust.robust = true;
    report.robust_held_out = validate_out_of_sample(config, logs, report.applied_time_offset_s, windows, robust,
                                                    settings.validation, settings.folds);
    report.robust_held_out_checked = true;
  }
  return report;
}

std::string fit_residuals_csv(const ReplayConfig& config, const OdometryFitSettings& settings, const OdometryFitReport& report) {
  FitInput in = fit_input(config);
  for (TimedPose& pose : in.truth) pose.t_s -= report.applied_time_offset_s - config.truth_time_offset_s;
  const std::vector<MotionWindow> windows = cut_windows(in, settings.window_s, nullptr);
  std::string csv = "kind,z,travelled_m,turned_rad\n";
  char line[120];
  for (const NormalizedResidual& r : range_residuals(windows, report.fit, options_of(settings))) {
    std::snprintf(line, sizeof line, "range,%.9g,%.9g,%.9g\n", r.z, r.travelled_m, r.turned_rad);
    csv += line;
  }
  for (const NormalizedResidual& r : heading_residuals(windows, report.fit)) {
    std::snprintf(line, sizeof line, "heading,%.9g,%.9g,%.9g\n", r.z, r.travelled_m, r.turned_rad);
    csv += line;
  }
  return csv;
}

// Long: the report's text, section after section as the user reads it.
std::string OdometryFitReport::report(const std::string& config_file) const {
  std::string out;
  char line[600];
  std::snprintf(line, sizeof line, "driftlab fit: %s: %zu windows of %.3g s (%zu straight ones for kR, %zu moving for kθ and kD)\n",
                config_file.c_str(), windows, window_s, fit.range_windows, fit.heading_windows);
  out += line;
  out += gap_lines(gaps);
  if (windows_across_gaps > 0) {
    std::snprintf(line, sizeof line, "  %zu windows left out: each spans a gap in the velocities (its motion was not measured)\n",
                  windows_across_gaps);
    out += line;
  }
  if (time_offset.estimated) {
    std::snprintf(line, sizeof line,
                  "clocks: the truth's runs %.4f s [%.4f, %.4f] ahead of the odometry's (from the turn rates over %zu stretches); "
                  "%s%.4f s\n",
                  time_offset.value_s, time_offset.low_s, time_offset.high_s, time_offset.stretches, "applied: ",
                  applied_time_offset_s);
  } else {
    std::snprintf(line, sizeof line, "clocks: their offset was not estimated (%s); applied: %.4f s\n", time_offset.why_not.c_str(),
                  applied_time_offset_s);
  }
  out += line;
  // An offset outside its interval and over a millisecond from the one applied sets every window's error.
  if (time_offset.estimated && (applied_time_offset_s < time_offset.low_s || applied_time_offset_s > time_offset.high_s) &&
      std::abs(applied_time_offset_s - time_offset.value_s) > 1e-3) {
    out += "  the clocks are apart by more than the interval allows and the offset is not applied: the windows below compare "
           "odometry with truth from another moment (give --time-offset auto)\n";
  }
  const auto row = [&](const char* name, const FittedParameter& p, const char* unit, double to_notes, const char* notes_unit) {
    std::snprintf(line, sizeof line, "  %-22s %12.6g %-9s [%.6g, %.6g]   = %.6g %s [%.6g, %.6g]\n", name, p.value, unit, p.low,
                  p.high, p.value * to_notes, notes_unit, p.low * to_notes, p.high * to_notes);
    out += line;
  };
  const double deg = 180.0 / M_PI;
  if (fit.range_fitted) {
    row("kR (range)", fit.k_range_m2_per_m, "m²/m", 1e6, "mm²/m");
  } else {
    out += "  kR                     not fitted: " + fit.range_not_fitted_because + "\n";
  }
  if (fit.turn_fitted) row("kθ (turn)", fit.k_turn_rad2_per_rad, "rad²/rad", deg, "deg²/deg");
  if (fit.drift_fitted) row("kD (drift)", fit.k_drift_rad2_per_m, "rad²/m", deg * deg, "deg²/m");
  if (!fit.heading_fitted) {
    const char* which = fit.turn_fitted ? "kD" : fit.drift_fitted ? "kθ" : "kθ, kD";
    std::snprintf(line, sizeof line, "  %-22s not fitted: ", which);
    out += line + fit.heading_not_fitted_because + "\n";
  }
  if (fit.systematic) {
    const auto scale = [&](const char* name, const FittedParameter& p, const char* unit) {
      std::snprintf(line, sizeof line, "  %-22s %12.8g %-9s [%.8g, %.8g]\n", name, p.value, unit, p.low, p.high);
      out += line;
    };
    if (fit.range_fitted) scale("distance_scale", fit.distance_scale, "");
    if (fit.turn_fitted) scale("turn_scale", fit.turn_scale, "");
    if (fit.drift_fitted) scale("drift_rad_per_m", fit.drift_rad_per_m, "rad/m");
  }
  if (bootstrap.applied) {
    std::snprintf(line, sizeof line,
                  "  (95%% intervals: a block bootstrap over time, %d resampled logs of blocks of %zu consecutive windows; "
                  "variances clipped at 0; %s%d rounds of the alternating fit)\n",
                  bootstrap.replicates, bootstrap.block_windows, fit.robust ? "robust: 3σ trimming; " : "", fit.iterations);
  } else {
    std::snprintf(line, sizeof line,
                  "  (95%% intervals: kR chi-square, the rest from the Fisher information, taking the windows as independent; "
                  "variances clipped at 0; %s%d rounds of the alternating fit)\n",
                  fit.robust ? "robust: 3σ trimming; " : "", fit.iterations);
  }
  out += line;
  std::snprintf(line, sizeof line,
                "  consecutive windows' residuals correlate at %.2f (distance) and %.2f (heading): 0 if they are independent\n",
                bootstrap.range_lag1_correlation, bootstrap.heading_lag1_correlation);
  out += line;
  const auto spread = [&](const char* what, const ResidualSpread& r) {
    if (r.windows == 0) return;
    std::snprintf(line, sizeof line,
                  "residuals, %s: %zu windows, normalized spread %.3f (1 if the model holds), excess kurtosis %.2f (0), "
                  "beyond ±2σ %.2f%% (4.55%%), beyond ±3σ %.2f%% (0.27%%)%s\n",
                  what, r.windows, r.std_dev, r.excess_kurtosis, 100.0 * r.beyond_2, 100.0 * r.beyond_3,
                  r.trimmed > 0 ? (", " + std::to_string(r.trimmed) + " trimmed").c_str() : "");
    out += line;
  };
  spread("distance", fit.range_spread);
  spread("heading", fit.heading_spread);
  if (std::max(fit.range_spread.excess_kurtosis, fit.heading_spread.excess_kurtosis) > 3.0 && !fit.robust) {
    out += "  the residuals are heavy-tailed: a few windows set the variances";
    if (!robust_held_out_checked) {
      out += "; --robust leaves out those beyond 3σ\n";
    } else if (robust_held_out.pooled.checked && held_out.pooled.checked &&
               robust_held_out.pooled.in_band > held_out.pooled.in_band) {
      std::snprintf(line, sizeof line, "; --robust (3σ trimming) predicts the held-out data better: %.1f%% inside the χ² band "
                    "against %.1f%%\n", 100.0 * robust_held_out.pooled.in_band, 100.0 * held_out.pooled.in_band);
      out += line;
    } else {
      out += "; --robust (3σ trimming) would not predict the held-out data better, so this fit stands\n";
    }
  }
  out += "window lengths:";
  for (const WindowLengthFit& w : window_lengths) {
    std::snprintf(line, sizeof line, "  %.3g s (%zu): kR %.3g, kθ %.3g, kD %.3g;", w.window_s, w.windows,
                  w.fit.k_range_m2_per_m.value, w.fit.k_turn_rad2_per_rad.value, w.fit.k_drift_rad2_per_m.value);
    out += line;
  }
  out += window_lengths_agree ? "  they agree (their intervals share a value)\n"
                              : "  they differ (" + window_lengths_differ + "): the errors do not grow with the motion as the "
                                "model says (correlated over time?)\n";
  const auto consistency = [&](const char* what, const FitConsistency& c) {
    std::snprintf(line, sizeof line,
                  "%s: NEES mean %.3f, median %.3f (3 and 2.37 when consistent); inside the 3-dof χ² band %.1f%% (95%%), "
                  "below %.1f%% (2.5%%), above %.1f%% (2.5%%); inside its 95%% ellipse %.1f%% of the time; ATE %.4f m",
                  what, c.nees_mean, c.nees_median, 100.0 * c.in_band, 100.0 * c.below_band, 100.0 * c.above_band,
                  100.0 * c.in_95_fraction, c.ate_m);
    out += line;
    if (c.degenerate > 0) out += "; " + std::to_string(c.degenerate) + " samples degenerate (counted above the band)";
    out += "\n";
  };
  if (!in_sample.checked) {
    out += "the Gaussian pose was not checked: " + in_sample.not_checked_because + "\n";
    return out;
  }
  consistency("the Gaussian pose with this model over the log it was fitted on", in_sample);
  if (held_out.scheme == FitValidation::kNone) {
    out += "held out: not validated (--validate none): nothing says this model predicts motion it was not fitted on\n";
  } else if (!held_out.pooled.checked) {
    out += "held out (" + held_out.scheme_text() + "): " + held_out.fails_because + "\n";
  } else {
    const std::string label = "held out (" + held_out.scheme_text() + ", " + std::to_string(held_out.folds_checked) + " of " +
                              std::to_string(held_out.folds) + (held_out.folds == 1 ? " block)" : " blocks)");
    consistency(label.c_str(), held_out.pooled);
    out += held_out.holds ? "  the model holds on data it was not fitted on\n"
                          : "  the model FAILS on data it was not fitted on: " + held_out.fails_because +
                                "; it claims less error than the robot makes (a systematic error that changes, or errors "
                                "that grow faster than the model's)\n";
  }
  return out;
}

std::string OdometryFitReport::yaml_block(const std::string& config_file) const {
  char text[800];
  if (!fit.complete()) {  // no model to paste: what was fitted, and why the rest was not
    std::snprintf(text, sizeof text, "# driftlab fit %s: %zu windows of %.3g s; not a whole model:", config_file.c_str(), windows,
                  window_s);
    std::string block = text;
    for (const auto& [fitted, name, value] : {std::tuple{fit.range_fitted, "kR", fit.k_range_m2_per_m.value},
                                              std::tuple{fit.turn_fitted, "kθ", fit.k_turn_rad2_per_rad.value},
                                              std::tuple{fit.drift_fitted, "kD", fit.k_drift_rad2_per_m.value}}) {
      if (!fitted) continue;
      std::snprintf(text, sizeof text, " %s = %.6g,", name, value);
      block += text;
    }
    block += " but\n";
    if (!fit.range_fitted) block += "# kR was not fitted: " + fit.range_not_fitted_because + "\n";
    if (!fit.heading_fitted) {
      block += std::string("# ") + (fit.turn_fitted ? "kD was" : fit.drift_fitted ? "kθ was" : "kθ and kD were") +
               " not fitted: " + fit.heading_not_fitted_because + "\n";
    }
    return block;
  }
  std::string verdict;
  if (held_out.scheme == FitValidation::kNone) {
    verdict = "# not validated on held-out data (--validate none)\n";
  } else if (!held_out.pooled.checked) {
    verdict = "# not validated on held-out data: " + held_out.fails_because + "\n";
  } else if (held_out.holds) {
    std::snprintf(text, sizeof text, "# held out (%s): NEES mean %.2f, %.1f%% inside the χ² band: it holds\n",
                  held_out.scheme_text().c_str(), held_out.pooled.nees_mean, 100.0 * held_out.pooled.in_band);
    verdict = text;
  } else {
    verdict = "# WARNING: this model FAILS on held-out data (" + held_out.scheme_text() + "): " + held_out.fails_because +
              ". A filter with it will be overconfident on new data.\n";
  }
  std::snprintf(text, sizeof text,
                "# driftlab fit %s: %zu windows of %.3g s; put under a gaussian or samples estimator\n"
                "%s"
                "error_model: {k_range_m2_per_m: %.6g, k_turn_rad2_per_rad: %.6g, k_drift_rad2_per_m: %.6g}\n",
                config_file.c_str(), windows, window_s, verdict.c_str(), fit.k_range_m2_per_m.value,
                fit.k_turn_rad2_per_rad.value, fit.k_drift_rad2_per_m.value);
  std::string block = text;
  if (fit.systematic) {
    std::snprintf(text, sizeof text, "correction: {distance_scale: %.9g, turn_scale: %.9g, drift_rad_per_m: %.6g}\n",
                  fit.distance_scale.value, fit.turn_scale.value, fit.drift_rad_per_m.value);
    block += text;
    // The correction's own 1σ (from its 95% interval), as the augmented Gaussian pose's prior.
    const auto sigma = [](const FittedParameter& p) { return (p.high - p.low) / (2.0 * 1.959963984540054); };
    std::snprintf(text, sizeof text,
                  "# systematic_prior: {distance_scale_sigma: %.3g, turn_scale_sigma: %.3g, drift_sigma_rad_per_m: %.3g}\n"
                  "#   (the correction's 1σ on this log: for a gaussian that carries it in its state; widen it where the robot,\n"
                  "#   its load or its floor may change)\n",
                  sigma(fit.distance_scale) / std::abs(fit.distance_scale.value),
                  sigma(fit.turn_scale) / std::abs(fit.turn_scale.value), sigma(fit.drift_rad_per_m));
    block += text;
  }
  if (std::abs(applied_time_offset_s) >= 5e-7) {  // what a microsecond's resolution shows
    std::snprintf(text, sizeof text, "# and under the replay config's truth: time_offset_s: %.6f\n", applied_time_offset_s);
    block += text;
  }
  return block;
}

}  // namespace driftlab
