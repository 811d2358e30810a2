// SPDX-License-Identifier: Apache-2.0
// An estimate made outside driftlab scored against the truth, as
// `driftlab score` reports it: the poses matched by their stamps (evo's
// nearest stamp within a bound, or the truth interpolated on SE(2) at each
// estimated stamp), the estimate aligned (none, origin, SE(2), Sim(2)), evo's
// APE and RPE with their statistics, and driftlab's own metrics of a run
// (ATE, RPE per metre, heading, and NEES and in95 when the estimate carries
// a covariance, turned with the alignment).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "estimators/ape_rpe.h"
#include "estimators/trajectory_alignment.h"
#include "estimators/trajectory_metrics.h"
#include "sim/logs/time_offset.h"
#include "sim/logs/trajectory_file.h"

namespace driftlab {

struct ScoreSettings {
  double max_difference_s = 0.01;  // evo's --t_max_diff
  double offset_s = 0.0;           // added to the estimate's stamps (evo's --t_offset)
  double offset_search_s = 0.0;    // > 0: the offset estimated within ± this instead (time_offset.h)
  bool interpolate = false;        // the truth interpolated at each estimated stamp, instead of the nearest
  double truth_max_gap_s = 1.0;    // interpolating: across gaps in the truth up to this
  TrajectoryAlignment alignment = TrajectoryAlignment::kNone;
  double rpe_delta = 1.0;          // evo's --delta
  RpeDelta rpe_unit = RpeDelta::kFrames;
  double rpe_segment_m = 1.0;      // driftlab's RPE per metre: the stretch
};

struct TrajectoryScore {
  std::string name;
  std::size_t matched = 0, unmatched = 0;  // the estimate's poses with a true one, and without
  double offset_s = 0.0;                    // added to its stamps: given, or estimated
  std::optional<TimeOffsetEstimate> offset_estimate;
  Similarity2 alignment;
  ErrorStatistics ape_translation_m, ape_rotation_rad, rpe_translation_m, rpe_rotation_rad;
  TrajectoryMetrics metrics;    // driftlab's, over the matched and aligned poses
  std::string covariance_note;  // why a covariance given was not used for NEES, or empty
  std::size_t tilted = 0;       // poses past the tilt bound (warned of)
};

// std::invalid_argument never; a ConfigError at the estimate's file for
// fewer than two matched poses (with the two spans in the message), for
// trajectories stamped one way and matched another (KITTI with TUM), or for
// an offset that cannot be estimated (unstamped, too short, a truth that holds still).
TrajectoryScore score_trajectory(const TrajectoryFile& truth, const TrajectoryFile& estimate, const ScoreSettings& settings);

// The metrics a score names, as an expectation names them: evo's
// ("ape_translation_rmse_m", "rpe_rotation_max_rad", ...) and driftlab's
// (TrajectoryMetrics::names()), with their values.
std::vector<std::pair<std::string, double>> score_values(const TrajectoryScore& score);

}  // namespace driftlab
