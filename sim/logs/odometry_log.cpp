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
        }
        log.increments.push_back(step);
        break;
      }
    }
  }
  if (log.gaps > kGapEventsListed) {
    log.events.push_back({log.last_t_s, "log", std::to_string(log.gaps - kGapEventsListed) + " more gaps over " +
                                                   seconds(settings.max_gap_s) + " not listed"});
  }
  if (log.repeats_dropped > 0 || log.out_of_order > 0) {
    const char* rule = settings.format == OdometryLogFormat::kTicks ? "dropped" : "put back in order";
    log.events.push_back({log.first_t_s, "log", std::to_string(log.repeats_dropped) + " repeated lines dropped, " +
                                                    std::to_string(log.out_of_order) + " out-of-order stamps " + rule});
  }
  return log;
}

}  // namespace driftlab
