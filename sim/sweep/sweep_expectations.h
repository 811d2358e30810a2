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
  // The gate's power: the value beyond the bound that this many runs would
  // miss with 80% probability (a mean from the observed spread, a rate
  // exactly from the binomial); NaN where the gate has no interval to test
  // with (a percentile, the NEES band) or no run count could miss it.
  double detectable_80 = 0.0;
  // "FAILED mcl.success_rate = 0.8 [0.67, 0.89] (Wilson 95%): the whole interval lies below 0.9 (scenarios/x.yaml:60:19)"
  std::string describe() const;
};

// The true rate beyond `bound` (a min when `below`, else a max) that `runs`
// runs would show missed, by their Wilson 95% interval, with probability 0.8:
// exactly from the binomial. NaN when no count of successes of `runs` shows it.
double rate_detectable_80(double bound, bool below, std::size_t runs);
// The same for a mean judged by its Student-t 95% interval, given the runs'
// standard deviation: (t_0.975 + t_0.8) · sd / √runs beyond the bound.
double mean_detectable_80(double bound, bool below, double sd, std::size_t runs);

// `confidence`: of the rates' and means' intervals (0.95 unless a sequential
// sweep splits its error over its looks).
std::vector<SweepExpectationOutcome> check_sweep_expectations(const std::vector<SweepExpectation>& expectations,
                                                              const std::vector<CombinationAggregate>& combinations,
                                                              double confidence = 0.95);

// Whether an outcome is decided either way at its interval: shown missed,
// or its whole interval on the bound's side (percentiles and the NEES band,
// judged as they are, always are).
bool outcome_decided(const SweepExpectationOutcome& outcome);

}  // namespace driftlab
