// SPDX-License-Identifier: Apache-2.0
// `driftlab score SWEEP [RECORDED]`: a sweep written with `--bag`, each of
// whose runs was played into an estimator and its output recorded, scored as
// a sweep. Run by run, the truth is the run's bag (bags/<name>.bag) and the
// estimate what RECORDED holds under the same name: <name>.bag, a rosbag2
// folder <name>/, <name>.db3 or <name>.mcap, or a trajectory file <name>.tum, .csv,
// .kitti or .txt (without RECORDED, the bags' own /estimate/NAME topics).
// Each run's scores become its row, the rows a sweep's statistics, and the
// bounds file's `expect_sweep:` is judged on them as a scenario's is; the
// scores are written as a sweep folder, so that `driftlab compare` can set
// two estimators, or two versions of one, side by side.
//
// A run with nothing recorded, or whose recording cannot be scored (too few
// poses matched, a topic missing), is that run's error, and an error fails
// the whole score (exit 1), as a run that dies fails a sweep.
#pragma once

#include <string>

#include "tools/score_inputs.h"

namespace driftlab {

// Whether `path` is a sweep folder written with --bag (sweep.json and bags/).
bool is_sweep_with_bags(const std::string& path);

// Exit code: 0 every bound held (every run's `expect:` bounds when the file
// has no `expect_sweep:`), 1 a bound missed or a run in error, 2 bad input.
int score_sweep_command(const ScoreCommandOptions& options);

}  // namespace driftlab
