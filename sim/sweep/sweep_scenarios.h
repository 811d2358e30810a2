// SPDX-License-Identifier: Apache-2.0
// The scenario of each grid combination of a sweep: its file with the
// sweep's --set values and the combination's --grid values applied.
#pragma once

#include <vector>

#include "sim/run/scenario.h"
#include "sim/sweep/sweep_plan.h"

namespace driftlab {

// One scenario per combination, in combination order; throws ConfigError for
// a bad value, or when a combination names other estimators than the first
// (a sweep's rows and aggregates are per estimator).
std::vector<Scenario> load_combinations(const SweepPlan& plan);

}  // namespace driftlab
