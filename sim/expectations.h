// Checks a run against its scenario's accuracy thresholds (`expect:`).
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.h"
#include "sim/scenario_runner.h"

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

// Judges sampled resident memory against expect_memory: the growth from the
// first sample at or after after_s to the largest sample from then on. A run
// with no sample that late (it stopped early) fails.
MemoryOutcome check_memory(const MemoryExpectation& expectation, const std::vector<MemorySample>& memory);

}  // namespace driftlab
