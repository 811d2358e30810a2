// SPDX-License-Identifier: Apache-2.0
// The gates of `driftlab score`, from a small YAML file (`--expect FILE`):
//   expect:       {NAME: {METRIC: {min: a, max: b}}}  each estimate of each run,
//                 METRIC one of a score's (evo's APE/RPE statistics, driftlab's metrics);
//   expect_sweep: {NAME: {...}}                       a scored sweep's statistics,
//                 as a scenario's expect_sweep block says them.
// NAME is what an estimate is scored as. The convergence metrics need
// --localizes, as a run's need a localizing estimator. The file may be the
// scenario a bag came from: its `expect:` and `expect_sweep:` blocks are
// read, those on estimators not scored (and its `goals`) left out and said so.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/config/config_error.h"
#include "sim/logs/trajectory_score.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

struct ScoreBound {
  std::string estimate, metric;
  std::optional<double> min, max;
  SourcePosition where;
  std::string range_text() const;  // "<= 0.05", ">= 1", "in [0, 2]"
};

// What a bound may be checked against: the estimates scored.
struct ScoredEstimate {
  std::string name;
  bool has_covariance = false;
  bool localizes = false;
};

struct ScoreBounds {
  std::vector<ScoreBound> per_run;
  std::vector<SweepExpectation> sweep;  // read only when scoring a sweep
  std::vector<std::string> notes;       // a scenario's bounds left out, and why
};

// Throws ConfigError at the file, line and key of anything wrong: an
// estimate not scored (with the nearest name), a metric no score has, a
// convergence metric without --localizes, an `expect_sweep:` block when no
// sweep is scored.
ScoreBounds read_score_bounds(const std::string& path, const std::vector<ScoredEstimate>& estimates, bool sweep);

struct ScoreBoundOutcome {
  ScoreBound bound;
  double value = 0.0;
  bool held = false;  // a NaN (no NEES without a covariance, say) never holds
  // "MISSED: ekf.ape_translation_rmse_m = 0.0712, expected <= 0.05 (bounds.yaml:3:5)"
  std::string describe() const;
};

// Every bound judged against the score of its estimate (`scores` in the order of `names`).
std::vector<ScoreBoundOutcome> judge_score_bounds(const std::vector<ScoreBound>& bounds, const std::vector<std::string>& names,
                                                  const std::vector<TrajectoryScore>& scores);

}  // namespace driftlab
