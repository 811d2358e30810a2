// SPDX-License-Identifier: Apache-2.0
// `driftlab score --junit FILE`: a suite of the estimates scored (a testcase
// each, its scores in the output) and a suite of the `expect:` bounds (a
// missed bound is a failure), as CI servers read JUnit XML.
#pragma once

#include <string>
#include <vector>

#include "sim/logs/trajectory_score.h"
#include "tools/score_bounds.h"

namespace driftlab {

std::string score_junit(const std::string& truth_path, const std::vector<TrajectoryScore>& scores,
                        const std::vector<ScoreBoundOutcome>& outcomes);

}  // namespace driftlab
