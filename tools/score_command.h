// SPDX-License-Identifier: Apache-2.0
// `driftlab score TRUTH ESTIMATE...`: trajectories made outside driftlab
// (TUM, KITTI, CSV, a bag's topics, or a run folder's) scored against the
// truth with evo's association, alignment, APE and RPE, and driftlab's own
// metrics, each estimate gated by the bounds of an `expect:` file. With a
// sweep folder written with --bag as the truth, a folder of estimates (one a
// run) is scored as a sweep (tools/score_sweep.h).
#pragma once

#include "sim/config/json_text.h"
#include "tools/score_inputs.h"

namespace driftlab {

// Exit code: 0 scored (every bound held), 1 a bound missed (or, scoring a
// sweep, a run without a scorable estimate), 2 bad input.
int score_command(const ScoreCommandOptions& options);

// Scoring files (not a sweep folder): each estimate's scores (as --json
// gives them), the bounds' verdicts, and whether every bound held; the
// report for people on stdout when `report` (the command's own; the Python
// module's driftlab.score gives none).
struct FileScores {
  JsonValue scores, verdicts;
  bool passed = true;
};
FileScores score_files(const ScoreCommandOptions& options, bool report);

}  // namespace driftlab
