// SPDX-License-Identifier: Apache-2.0
// A robot's odometry as a log recorded it, in one of four forms:
//   ticks       t_s left_ticks right_ticks   cumulative wheel encoder counts (the robot's geometry turns them into motion)
//   increments  t_s delta_s_m delta_theta_rad   the motion since the previous line, in the robot's frame
//   velocities  t_s v_m_s omega_rad_s        integrated between consecutive stamps
//   poses       t_s x_m y_m theta_rad        the odometry's own pose (its odom frame); each
//                                            step is the wheel motion along the arc between two
//                                            poses (arc_increment_between)
// Real logs have irregular steps, repeated or out-of-order stamps and gaps;
// each is handled by a stated rule and counted in the log's events:
//   - a line repeating the previous one exactly (stamp and values) is dropped;
//   - ticks: a stamp earlier than the last kept one is dropped (the next line's
//     cumulative counts carry its motion); increments, velocities and poses
//     are put back in stamp order (a stable sort), since dropping would lose motion;
//   - a gap longer than max_gap_s: ticks, increments and poses keep it (its
//     motion is in the counts, the increment or the two poses, taken as one step); velocities are not
//     integrated across it (a break: the robot's speed there is unknown), and the
//     motion a hold would have given is reported;
//   - velocities: a gap up to max_gap_s (a step over kGapSteps times the log's
//     median step) is bridged: the trapezoid of the speeds either side, as
//     every step. The increment carries the variance of not knowing the
//     speeds between: the mean square error the same bridge makes over
//     every stretch of the gap's length within kBridgeWindow_s either side,
//     where the speeds were measured (Δs and Δθ each, and their product),
//     widened where those errors have heavier tails than a normal's until
//     ±1.96σ holds 95% of them;
//   - velocities use the trapezoid rule between stamps; a repeated stamp with
//     new values adds no motion and starts the next interval.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "estimators/encoder_reading.h"
#include "estimators/wheel_odometry.h"
#include "sim/logs/log_text.h"
#include "sim/session/run_result.h"

namespace driftlab {

enum class OdometryLogFormat { kTicks, kIncrements, kVelocities, kPoses };

// A velocity step is a gap when it is longer than this many median steps.
constexpr double kGapSteps = 3.0;
// The stretches of speeds this long either side of a gap size its variance.
constexpr double kBridgeWindow_s = 10.0;
// The fewest such stretches a gap's variance is taken from; with fewer
// (near the log's ends, the whole log too short), the gap is a break.
constexpr std::size_t kFewestBridgeStretches = 10;
// And the most, the nearest in time (half starting before the gap).
constexpr std::size_t kMostBridgeStretches = 2000;

struct OdometryLogSettings {
  OdometryLogFormat format = OdometryLogFormat::kTicks;
  double max_gap_s = 1.0;
};

// A motion ending at t_s, as the robot's odometry reported it (uncorrected).
struct TimedIncrement {
  double t_s = 0.0;
  OdometryIncrement increment;
};

struct OdometryLog {
  OdometryLogFormat format = OdometryLogFormat::kTicks;
  std::vector<EncoderReading> ticks;       // kTicks, in stamp order
  std::vector<TimedIncrement> increments;  // kIncrements, kVelocities and kPoses, in stamp order
  double first_t_s = 0.0;  // the first stamp (velocities: the first motion starts here)
  double last_t_s = 0.0;
  std::size_t lines = 0;
  std::size_t repeats_dropped = 0;
  std::size_t out_of_order = 0;  // dropped (ticks) or put back in order
  std::size_t gaps = 0;  // every gap listed: steps over max_gap_s, and (velocities) those bridged or too little measured around to be
  // Velocities: the steps (indices of increments) that cross a gap and carry no motion.
  std::vector<std::size_t> unintegrated;
  // Velocities: the steps bridged across a gap (each increment carries its
  // added variance), their total time and the variance they added in all.
  std::vector<std::size_t> bridged;
  double bridged_s = 0.0;
  IncrementVariance bridged_variance;
  double gap_threshold_s = 0.0;  // velocities: a step longer than this is a gap
  std::vector<RunEvent> events;  // source "log": each gap, and a summary of the rest

  std::size_t size() const { return format == OdometryLogFormat::kTicks ? ticks.size() : increments.size(); }
  double stamp(std::size_t i) const { return format == OdometryLogFormat::kTicks ? ticks[i].t_s : increments[i].t_s; }
};

// Throws ConfigError (file, line, column, field) for a malformed line, and
// for a log with fewer than two usable lines.
OdometryLog read_odometry_log(const std::string& path, const OdometryLogSettings& settings);
// The same rules over records from elsewhere (a bag's messages), in the
// columns of the format; `source` names them in errors.
OdometryLog odometry_log_from_records(std::vector<LogRecord> records, const OdometryLogSettings& settings,
                                      const LogSource& source);
// The columns of a format: {"t_s", "left_ticks", "right_ticks"} for ticks.
std::vector<std::string> odometry_log_columns(OdometryLogFormat format);

}  // namespace driftlab
