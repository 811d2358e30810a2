// SPDX-License-Identifier: Apache-2.0
// What `driftlab run` and `driftlab replay` print: each estimate's errors,
// localization's convergence, the events, the goals, every missed threshold
// and the files written.
#pragma once

#include <string>
#include <vector>

#include "sim/session/expectations.h"
#include "sim/run/scenario_runner.h"

namespace driftlab {

// Prints the report of a finished run (or replay) written to `out_dir`; returns
// its exit code: 0 when every threshold held, 1 when one was missed or the
// robot tipped over. Notes the folder for --json (command_output.h).
int report_run(const RunResult& result, const std::vector<ExpectationOutcome>& outcomes, const std::string& out_dir);

}  // namespace driftlab
