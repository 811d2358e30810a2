// SPDX-License-Identifier: Apache-2.0
// `driftlab bench --sweep N`: a sweep of N seeded runs of a scenario on one
// worker process and on two, end to end (forking, the runs, aggregation and
// writing the folder); the throughput of each, the speed-up, and the sweep's
// own overhead: its wall time on one worker beyond the runs' own time.
#pragma once

#include <string>

namespace driftlab {

int run_sweep_bench(const std::string& scenario_path, int runs, int repeats);

}  // namespace driftlab
