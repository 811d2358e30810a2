// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/odometry_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// Speed changes over the ordinary steps (0 < Δt ≤ gap_threshold_s) of
// velocity records [from, to): the change into record j is over (j−1, j].
SpeedChangeSums speed_changes(const std::vector<LogRecord>& records, std::size_t from, std::size_t to, double gap_threshold_s) {
  SpeedChangeSums sums;
  for (std::size_t j = std::max<std::size_t>(from, 1); j < to; ++j) {
    const std::vector<double>& a = records[j - 1].values;
    const std::vector<double>& b = records[j].values;
    const double dt = b[0] - a[0];
    if (dt > 0.0 && dt <= gap_threshold_s) sums.add(b[1] - a[1], b[2] - a[2], dt);
  }
  return sums;
}

// The speed changes that size the variance of the gap ending at record i:
// those within kBridgeWindow_s either side, and the gap's own; the whole
// log's when too few lie near it.
SpeedChangeSums speed_changes_around(const std::vector<LogRecord>& records, std::size_t i, double gap_threshold_s,
                                     const SpeedChangeSums& whole_log) {
  std::size_t from = i - 1, to = i + 1;
  while (from > 0 && records[from - 1].values[0] >= records[i - 1].values[0] - kBridgeWindow_s) --from;
  while (to < records.size() && records[to].values[0] <= records[i].values[0] + kBridgeWindow_s) ++to;
  SpeedChangeSums sums = speed_changes(records, from, i, gap_threshold_s);
  const SpeedChangeSums after = speed_changes(records, i + 1, to, gap_threshold_s);
  sums.v2 += after.v2, sums.w2 += after.w2, sums.vw += after.vw, sums.dt_s += after.dt_s, sums.steps += after.steps;
  constexpr std::size_t kFewestNear = 4;
  if (sums.steps < kFewestNear) sums = whole_log;
  const std::vector<double>& a = records[i - 1].values;
  const std::vector<double>& b = records[i].values;
  sums.add(b[1] - a[1], b[2] - a[2], b[0] - a[0]);
  return sums;
}

}  // namespace

IncrementVariance bridge_variance(const SpeedChangeSums& sums, double gap_s) {
  IncrementVariance added;
  if (!(sums.dt_s > 0.0)) return added;
  const double cube = gap_s * gap_s * gap_s / 12.0;  // Var ∫ of a unit Brownian bridge over T
  added.s_m2 = sums.v2 / sums.dt_s * cube;
  added.theta_rad2 = sums.w2 / sums.dt_s * cube;
  added.s_theta_m_rad = sums.vw / sums.dt_s * cube;
  return added;
}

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
  SpeedChangeSums whole_log;
  if (settings.format == OdometryLogFormat::kVelocities) {
    log.gap_threshold_s = kGapSteps * median_positive_step(kept);
    whole_log = speed_changes(kept, 0, kept.size(), log.gap_threshold_s);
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
        const std::vector<double>& p = kept[i - 1].values;
        TimedIncrement step{t, {0.5 * (p[1] + v[1]) * gap, 0.5 * (p[2] + v[2]) * gap, 0.0}};  // trapezoid
        if (gap > settings.max_gap_s) {
          char what[160];
          std::snprintf(what, sizeof what, "not integrated (%.3f m and %.4f rad at the speeds either side)",
                        step.increment.delta_s_m, step.increment.delta_theta_rad);
          note_gap(&log, t - gap, t, what);
          step.increment = {};
          log.unintegrated.push_back(log.increments.size());
        } else if (gap > log.gap_threshold_s) {
          step.increment.added = bridge_variance(speed_changes_around(kept, i, log.gap_threshold_s, whole_log), gap);
          log.bridged.push_back(log.increments.size());
          log.bridged_s += gap;
          log.bridged_variance += step.increment.added;
          char what[200];
          std::snprintf(what, sizeof what, "bridged at the speeds either side (%.3f m and %.4f rad, σ %.3f m and %.4f rad)",
                        step.increment.delta_s_m, step.increment.delta_theta_rad, std::sqrt(step.increment.added.s_m2),
                        std::sqrt(step.increment.added.theta_rad2));
          note_gap(&log, t - gap, t, what);
        }
        log.increments.push_back(step);
        break;
      }
    }
  }
  if (log.gaps > kGapEventsListed) {
    log.events.push_back({log.last_t_s, "log", std::to_string(log.gaps - kGapEventsListed) + " more gaps not listed"});
  }
  if (!log.bridged.empty()) {
    char what[240];
    std::snprintf(what, sizeof what,
                  "%zu gaps (steps over %.3f s) bridged, %.3f s in all, adding variance %.3g m² and %.3g rad² "
                  "(σ %.3f m and %.4f rad)",
                  log.bridged.size(), log.gap_threshold_s, log.bridged_s, log.bridged_variance.s_m2,
                  log.bridged_variance.theta_rad2, std::sqrt(log.bridged_variance.s_m2), std::sqrt(log.bridged_variance.theta_rad2));
    log.events.push_back({log.last_t_s, "log", what});
  }
  if (log.repeats_dropped > 0 || log.out_of_order > 0) {
    const char* rule = settings.format == OdometryLogFormat::kTicks ? "dropped" : "put back in order";
    log.events.push_back({log.first_t_s, "log", std::to_string(log.repeats_dropped) + " repeated lines dropped, " +
                                                    std::to_string(log.out_of_order) + " out-of-order stamps " + rule});
  }
  return log;
}

}  // namespace driftlab
