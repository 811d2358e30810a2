// SPDX-License-Identifier: Apache-2.0
// Ground truth of a log: TUM files (t x y z qx qy qz qw; the heading is the
// rotation's yaw) or plain text (t x y theta), in the map frame; '#' comments.
// Stamps must increase: a repeated stamp keeps its first pose and an
// out-of-order one is dropped, both counted. Ground truth at another rate than
// the odometry is interpolated at the estimates' stamps, position linearly and
// heading on the circle, never extrapolated beyond its span nor across a gap.
#pragma once

#include <cstddef>
#include <string>

#include "estimators/trajectory.h"
#include "sim/logs/log_text.h"

namespace driftlab {

enum class TruthLogFormat { kTum, kPlain };

struct TruthLog {
  Trajectory poses;
  std::size_t dropped = 0;  // repeated or out-of-order stamps
};

// Throws ConfigError (file, line, column, field) for a malformed line, and for
// fewer than two poses.
TruthLog read_truth_log(const std::string& path, TruthLogFormat format);
// The same rules over plain records (t_s x_m y_m theta_rad) from elsewhere
// (a bag's messages); `source` names them in errors.
TruthLog truth_log_from_records(const std::vector<LogRecord>& records, const LogSource& source);

// The pose at t_s: exactly a logged pose at its own stamp, interpolated
// between the two around t_s when they are at most max_gap_s apart; false
// outside the span or inside a longer gap.
bool interpolate_truth(const Trajectory& truth, double t_s, double max_gap_s, Pose2* pose);
// Between two poses a < t_s < b: position linearly, heading along the shorter turn.
Pose2 interpolate_pose(const TimedPose& a, const TimedPose& b, double t_s);

}  // namespace driftlab
