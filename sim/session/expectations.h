// SPDX-License-Identifier: Apache-2.0
// Checks a run against its scenario's accuracy thresholds (`expect:`).
#pragma once

#include <string>
#include <vector>

#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

struct ExpectationOutcome {
  Expectation expectation;
  double value = 0.0;  // NaN (e.g. RPE of a run shorter than one stretch) never passes
  bool passed = false;
  // "dead_reckoning.final_position_error_m = 0.4213, expected <= 0.3 (scenarios/x.yaml:40:9)"
  std::string describe() const;
};

std::vector<ExpectationOutcome> check_expectations(const std::vector<Expectation>& expectations,
                                                   const RunResult& result);

// Whether a run passed: every outcome held, the robot did not tip over, no
// estimate went non-finite, and its memory (when bounded) held.
bool run_passed(const RunResult& result, const std::vector<ExpectationOutcome>& outcomes);

}  // namespace driftlab
