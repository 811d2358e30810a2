// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/odometry_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"

namespace driftlab {

namespace {

constexpr std::size_t kGapEventsListed = 50;

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", s);
  return text;
}

void note_gap(OdometryLog* log, double from_s, double to_s, const std::string& what) {
  ++log->gaps;
  if (log->gaps <= kGapEventsListed) {
    log->events.push_back({to_s, "log", "gap of " + seconds(to_s - from_s) + " after " + seconds(from_s) + ": " + what});
  }
}

// The median of the positive steps between consecutive stamps (0 when none).
double median_positive_step(const std::vector<LogRecord>& records) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const double dt = records[i].values[0] - records[i - 1].values[0];
    if (dt > 0.0) steps.push_back(dt);
  }
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

// Velocity records' running trapezoid integrals (Δs and Δθ from the first
// record to each) and running counts of the gaps among their steps: a
// stretch (a, b] holds no gap when the counts at a and b are equal.
struct SpeedIntegrals {
  std::vector<double> s_m, theta_rad;
  std::vector<std::size_t> gaps;

  SpeedIntegrals(const std::vector<LogRecord>& records, double gap_threshold_s)
      : s_m(records.size(), 0.0), theta_rad(records.size(), 0.0), gaps(records.size(), 0) {
    for (std::size_t j = 1; j < records.size(); ++j) {
      const std::vector<double>& p = records[j - 1].values;
      const std::vector<double>& v = records[j].values;
      const double dt = v[0] - p[0];
      s_m[j] = s_m[j - 1] + 0.5 * (p[1] + v[1]) * dt;
      theta_rad[j] = theta_rad[j - 1] + 0.5 * (p[2] + v[2]) * dt;
      gaps[j] = gaps[j - 1] + (dt > gap_threshold_s);
    }
  }
};

// The variance of bridging the gap that ends at record i (its step from
// record i − 1): the mean square error (about 0, so that a bias counts) of
// the same bridge over each stretch of at least its length, with no gap in
// it, that starts and ends within kBridgeWindow_s of the gap; their count
// in *stretches. A filter's 95% region is what a gate or a score reads, so
// each variance is widened, where its errors have heavier tails than a
// normal's, until ±1.96σ holds 95% of them (the covariance keeps its
// correlation).
IncrementVariance bridge_variance(const std::vector<LogRecord>& records, const SpeedIntegrals& integrals, std::size_t i,
                                  std::size_t* stretches) {
  const double gap_s = records[i].values[0] - records[i - 1].values[0];
  const double from_s = records[i - 1].values[0] - kBridgeWindow_s, to_s = records[i].values[0] + kBridgeWindow_s;
  std::size_t a = static_cast<std::size_t>(
      std::lower_bound(records.begin(), records.end(), from_s, [](const LogRecord& r, double t) { return r.values[0] < t; }) -
      records.begin());
  // At most kMostBridgeStretches / 2 starts either side: a gap's work is bounded however dense the log.
  a = std::max(a, i - 1 - std::min(i - 1, kMostBridgeStretches / 2));
  const std::size_t last_start = std::min(records.size(), i + kMostBridgeStretches / 2);
  double ss = 0.0, tt = 0.0, st = 0.0;
  std::size_t n = 0, b = a;
  std::vector<double> abs_s, abs_theta;
  for (; a < last_start; ++a) {
    const double t_a = records[a].values[0];
    b = std::max(b, a + 1);
    while (b < records.size() && records[b].values[0] < t_a + gap_s) ++b;
    if (b == records.size() || records[b].values[0] > to_s) break;
    if (integrals.gaps[b] != integrals.gaps[a]) continue;  // it crosses a gap (this one, or another)
    const std::vector<double>& u = records[a].values;
    const std::vector<double>& v = records[b].values;
    const double length = v[0] - u[0];
    const double e_s = integrals.s_m[b] - integrals.s_m[a] - 0.5 * (u[1] + v[1]) * length;
    const double e_theta = integrals.theta_rad[b] - integrals.theta_rad[a] - 0.5 * (u[2] + v[2]) * length;
    ss += e_s * e_s, tt += e_theta * e_theta, st += e_s * e_theta;
    abs_s.push_back(std::abs(e_s));
    abs_theta.push_back(std::abs(e_theta));
    ++n;
  }
  *stretches = n;
  if (n == 0) return {};
  const double count = static_cast<double>(n);
  IncrementVariance added{ss / count, tt / count, st / count};
  const auto q95 = [](std::vector<double>& x) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(x.size()))) - 1;
    std::nth_element(x.begin(), x.begin() + static_cast<long>(k), x.end());
    return x[k] / 1.959963984540054;
  };
  const double scale_s = added.s_m2 > 0.0 ? std::max(1.0, std::pow(q95(abs_s), 2) / added.s_m2) : 1.0;
  const double scale_theta = added.theta_rad2 > 0.0 ? std::max(1.0, std::pow(q95(abs_theta), 2) / added.theta_rad2) : 1.0;
  added.s_m2 *= scale_s;
  added.theta_rad2 *= scale_theta;
  added.s_theta_m_rad *= std::sqrt(scale_s * scale_theta);
  return added;
}

// The velocity step that ends at record i: the trapezoid of the speeds at
// its ends; across a gap bridged with its variance, or, past max_gap_s or
// with too little measured around it, a break that carries no motion.
void add_velocity_step(const std::vector<LogRecord>& kept, std::size_t i, const SpeedIntegrals& integrals, double max_gap_s,
                       OdometryLog* log) {
  const double t = kept[i].values[0];
  const double gap = t - kept[i - 1].values[0];
  const std::vector<double>& v = kept[i].values;
  const std::vector<double>& p = kept[i - 1].values;
  TimedIncrement step{t, {0.5 * (p[1] + v[1]) * gap, 0.5 * (p[2] + v[2]) * gap, 0.0}};  // trapezoid
  std::size_t stretches = 0;
  if (gap > log->gap_threshold_s && gap <= max_gap_s) {
    step.increment.added = bridge_variance(kept, integrals, i, &stretches);
  }
  char what[240];
  if (gap > max_gap_s || (gap > log->gap_threshold_s && stretches < kFewestBridgeStretches)) {
    std::snprintf(what, sizeof what, "not integrated (%.3f m and %.4f rad at the speeds either side)%s",
                  step.increment.delta_s_m, step.increment.delta_theta_rad,
                  gap > max_gap_s ? "" : ": too few stretches of its length measured around it to bridge it");
    note_gap(log, t - gap, t, what);
    step.increment = {};
    log->unintegrated.push_back(log->increments.size());
  } else if (gap > log->gap_threshold_s) {
    log->bridged.push_back(log->increments.size());
    log->bridged_s += gap;
    log->bridged_variance += step.increment.added;
    std::snprintf(what, sizeof what,
                  "bridged at the speeds either side (%.3f m and %.4f rad, σ %.3g m and %.3g rad, from %zu stretches around it)",
                  step.increment.delta_s_m, step.increment.delta_theta_rad, std::sqrt(step.increment.added.s_m2),
                  std::sqrt(step.increment.added.theta_rad2), stretches);
    note_gap(log, t - gap, t, what);
  }
  log->increments.push_back(step);
}

// The log's summary events, after its steps: the gaps not listed one by
// one, the bridged gaps in all, and the lines dropped or put back in order.
void note_log_summary(OdometryLog* log) {
  if (log->gaps > kGapEventsListed) {
    log->events.push_back({log->last_t_s, "log", std::to_string(log->gaps - kGapEventsListed) + " more gaps not listed"});
  }
  if (!log->bridged.empty()) {
    char what[240];
    std::snprintf(what, sizeof what,
                  "%zu gaps (steps over %.3f s) bridged, %.3f s in all, adding variance %.3g m² and %.3g rad² "
                  "(σ %.3g m and %.3g rad)",
                  log->bridged.size(), log->gap_threshold_s, log->bridged_s, log->bridged_variance.s_m2,
                  log->bridged_variance.theta_rad2, std::sqrt(log->bridged_variance.s_m2), std::sqrt(log->bridged_variance.theta_rad2));
    log->events.push_back({log->last_t_s, "log", what});
  }
  if (log->repeats_dropped > 0 || log->out_of_order > 0) {
    const char* rule = log->format == OdometryLogFormat::kTicks ? "dropped" : "put back in order";
    log->events.push_back({log->first_t_s, "log", std::to_string(log->repeats_dropped) + " repeated lines dropped, " +
                                                    std::to_string(log->out_of_order) + " out-of-order stamps " + rule});
  }
}

}  // namespace

std::vector<std::string> odometry_log_columns(OdometryLogFormat format) {
  switch (format) {
    case OdometryLogFormat::kTicks: return {"t_s", "left_ticks", "right_ticks"};
    case OdometryLogFormat::kIncrements: return {"t_s", "delta_s_m", "delta_theta_rad"};
    case OdometryLogFormat::kVelocities: return {"t_s", "v_m_s", "omega_rad_s"};
    case OdometryLogFormat::kPoses: break;
  }
  return {"t_s", "x_m", "y_m", "theta_rad"};
}

OdometryLog read_odometry_log(const std::string& path, const OdometryLogSettings& settings) {
  return odometry_log_from_records(read_log_records(path, odometry_log_columns(settings.format)), settings, {path, ""});
}

// Long: the four formats' records (ticks, increments, velocities, poses)
// turned into increments under one set of rules for stamps and gaps.
OdometryLog odometry_log_from_records(std::vector<LogRecord> records, const OdometryLogSettings& settings,
                                      const LogSource& source) {
  OdometryLog log;
  log.format = settings.format;
  const std::vector<std::string> columns = odometry_log_columns(settings.format);
  log.lines = records.size();
  if (settings.format == OdometryLogFormat::kTicks) {
    for (const LogRecord& r : records) {
      for (int c : {1, 2}) {
        if (r.values[c] != std::floor(r.values[c]) || std::abs(r.values[c]) > 9.0e15) {
          throw ConfigError(source.at(r.line), source.prefix(r.line) + columns[c] + " must be a whole number of ticks");
        }
      }
    }
  }
  // Exact repeats of the line before.
  std::vector<LogRecord> kept;
  for (const LogRecord& r : records) {
    if (!kept.empty() && kept.back().values == r.values) {
      ++log.repeats_dropped;
      continue;
    }
    kept.push_back(r);
  }
  if (settings.format == OdometryLogFormat::kTicks) {
    std::vector<LogRecord> ordered;
    for (const LogRecord& r : kept) {
      if (!ordered.empty() && r.values[0] < ordered.back().values[0]) {
        ++log.out_of_order;  // dropped: the next reading's counts include its motion
        continue;
      }
      ordered.push_back(r);
    }
    kept.swap(ordered);
  } else {
    for (std::size_t i = 1; i < kept.size(); ++i) log.out_of_order += kept[i].values[0] < kept[i - 1].values[0];
    std::stable_sort(kept.begin(), kept.end(), [](const LogRecord& a, const LogRecord& b) { return a.values[0] < b.values[0]; });
  }
  if (kept.size() < 2) {
    throw ConfigError(source.at(0), source.topic.empty() ? "needs at least two usable lines of odometry"
                                                         : "topic " + source.topic + " needs at least two usable messages of odometry");
  }
  log.first_t_s = kept.front().values[0];
  log.last_t_s = kept.back().values[0];
  std::optional<SpeedIntegrals> integrals;
  if (settings.format == OdometryLogFormat::kVelocities) {
    log.gap_threshold_s = kGapSteps * median_positive_step(kept);
    integrals.emplace(kept, log.gap_threshold_s);
  }

  for (std::size_t i = 0; i < kept.size(); ++i) {
    const double t = kept[i].values[0];
    const double gap = i > 0 ? t - kept[i - 1].values[0] : 0.0;
    const std::vector<double>& v = kept[i].values;
    switch (settings.format) {
      case OdometryLogFormat::kTicks:
        if (gap > settings.max_gap_s) note_gap(&log, t - gap, t, "the counts across it taken as one step");
        log.ticks.push_back({t, static_cast<std::int64_t>(v[1]), static_cast<std::int64_t>(v[2])});
        break;
      case OdometryLogFormat::kIncrements:
        if (gap > settings.max_gap_s) note_gap(&log, t - gap, t, "its increment taken as one step");
        // The first line's motion happened before the log's start: not applied.
        log.increments.push_back({t, i == 0 ? OdometryIncrement{} : OdometryIncrement{v[1], v[2], 0.0}});
        break;
      case OdometryLogFormat::kPoses:
        if (gap > settings.max_gap_s) note_gap(&log, t - gap, t, "the motion between its two poses taken as one step");
        log.increments.push_back({t, i == 0 ? OdometryIncrement{}
                                            : arc_increment_between({kept[i - 1].values[1], kept[i - 1].values[2], kept[i - 1].values[3]},
                                                                    {v[1], v[2], v[3]})});
        break;
      case OdometryLogFormat::kVelocities: {
        if (i == 0) {  // velocities give motion between stamps: none up to the first
          log.increments.push_back({t, {}});
          break;
        }
        add_velocity_step(kept, i, *integrals, settings.max_gap_s, &log);
        break;
      }
    }
  }
  note_log_summary(&log);
  return log;
}

}  // namespace driftlab
