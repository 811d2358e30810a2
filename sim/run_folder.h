// Writes a run folder: truth.tum and <estimator>.tum (TUM: t x y z qx qy qz qw),
// trajectory.csv (truth and every estimate per sample), metrics.json and a copy
// of the scenario. The folder is written under a temporary name and renamed
// into place only when complete, so a half-written folder never passes for a
// result. An existing run folder at the same path is replaced; any other
// existing path is refused.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/expectations.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"

namespace driftlab {

// Throws std::runtime_error (naming the path) when the folder cannot be written.
// `extra_files` (paths inside the folder, e.g. a recorded log) go in with the rest.
void write_run_folder(const std::string& directory, const Scenario& scenario, const RunResult& result,
                      const std::vector<ExpectationOutcome>& outcomes,
                      const std::vector<std::pair<std::string, std::string>>& extra_files = {});

// The metrics.json text (also used by tests and the bench).
std::string metrics_json(const Scenario& scenario, const RunResult& result,
                         const std::vector<ExpectationOutcome>& outcomes);

}  // namespace driftlab
