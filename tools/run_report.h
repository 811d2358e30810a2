// SPDX-License-Identifier: Apache-2.0
// What `driftlab run` and `driftlab replay` print: each estimate's errors,
// localization's convergence, the events, the goals, every missed threshold
// and the files written.
#pragma once

#include <string>
#include <vector>

#include "sim/external/checked_estimator.h"
#include "sim/session/expectations.h"
#include "sim/run/scenario_runner.h"

namespace driftlab {

// Prints the report of a finished run (or replay) written to `out_dir`; returns
// its exit code: 0 when every threshold held, 1 when one was missed or the
// robot tipped over. Notes the folder for --json (command_output.h).
int report_run(const RunResult& result, const std::vector<ExpectationOutcome>& outcomes, const std::string& out_dir);

// A run an estimator failed: keeps `<out_dir>.failed` with the estimator's
// whole log when the failure carries one (write_failed_run_folder), then
// throws the failure again, its line naming that log. The run has no result.
[[noreturn]] void keep_failed_run(const EstimatorFailure& failure, const std::string& out_dir, const EstimationSetup& setup);

}  // namespace driftlab
