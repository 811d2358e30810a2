// SPDX-License-Identifier: Apache-2.0
// Judges a scenario's `expect_sweep:` bounds against a sweep's statistics,
// once for every grid combination (see SweepExpectation for the rule).
#pragma once

#include <string>
#include <vector>

#include "sim/run/scenario.h"
#include "sim/sweep/sweep_aggregate.h"

namespace driftlab {

struct SweepExpectationOutcome {
  SweepExpectation expectation;
  std::size_t combination = 0;
  std::string combination_text;  // "sonar.range_sigma_m=0.1", empty without a grid
  double value = 0.0;            // the rate, statistic or mean NEES
  double low = 0.0;              // its interval (the χ² band for NEES); NaN when there is none
  double high = 0.0;
  std::string interval;          // "Wilson 95%", "t 95%", "chi-square 95% band", "as measured"
  bool passed = false;
  // "FAILED mcl.success_rate = 0.8 [0.67, 0.89] (Wilson 95%): the whole interval lies below 0.9 (scenarios/x.yaml:60:19)"
  std::string describe() const;
};

std::vector<SweepExpectationOutcome> check_sweep_expectations(const std::vector<SweepExpectation>& expectations,
                                                              const std::vector<CombinationAggregate>& combinations);

}  // namespace driftlab
