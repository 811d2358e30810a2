// SPDX-License-Identifier: Apache-2.0
// Judges a scenario's `expect_sweep:` bounds against a sweep's statistics,
// once for every grid combination (see SweepExpectation for the rule).
#pragma once

#include <limits>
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
  // fail with 80% probability (a mean from the observed spread, a rate
  // exactly from the binomial; for the NEES band, the NEES average above it,
  // with detectable_80_below the one below it); NaN where the gate has none.
  double detectable_80 = 0.0;
  double detectable_80_below = 0.0;
  // A percentile's (judged as measured): the share of runs beyond the bound
  // at which the gate fails with 80% probability, whatever the distribution.
  double detectable_share_80 = 0.0;
  // Runs whose value of the metric was ±∞ (the worst case): the bound fails.
  std::size_t infinite_runs = 0;
  // "FAILED mcl.success_rate = 0.8 [0.67, 0.89] (Wilson 95%): the whole interval lies below 0.9 (scenarios/x.yaml:60:19)"
  std::string describe() const;
};

// The true rate beyond `bound` (a min when `below`, else a max) that `runs`
// runs would fail, by their Wilson interval at `confidence`, with
// probability 0.8: exactly from the binomial. With `prove` a count fails
// when its interval reaches beyond the bound. NaN when no count fails.
double rate_detectable_80(double bound, bool below, std::size_t runs, double confidence = 0.95, bool prove = false);
// The same for a mean judged by its Student-t interval at `confidence`,
// given the runs' standard deviation: (t_c + t_0.8) · sd / √runs beyond the
// bound; with `prove` the bound itself.
double mean_detectable_80(double bound, bool below, double sd, std::size_t runs, double confidence = 0.95, bool prove = false);
// The percentile p of `runs` values (judged as measured) lies beyond a bound
// for certain once enough runs do; the share of runs beyond it at which that
// many do with probability 0.8, from the binomial.
double percentile_share_detectable_80(double percentile_p, bool below, std::size_t runs);
// The NEES averages, above and below the chi-square 95% band over `runs`
// runs, that leave it with probability 0.8 under the band's own model.
struct NeesBandPower {
  double above = std::numeric_limits<double>::quiet_NaN();
  double below = std::numeric_limits<double>::quiet_NaN();
};
NeesBandPower nees_band_detectable_80(std::size_t runs);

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
