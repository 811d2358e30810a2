// SPDX-License-Identifier: Apache-2.0
// Descriptive statistics of a set of independent values (one per seeded run,
// say) with their 95% intervals: the mean's by Student's t, a proportion's by
// Wilson's score interval.
#pragma once

#include <cstddef>
#include <vector>

namespace driftlab {

struct SampleSummary {
  std::size_t count = 0;       // finite values summarized
  std::size_t non_finite = 0;  // NaN or infinite values left out of everything below
  std::size_t infinite = 0;    // of those, ±∞ (a worst-case score), which a bound must not ignore
  double mean = 0.0;
  double standard_deviation = 0.0;  // divides by n − 1 (Eq 1-6); NaN for one value
  double median = 0.0;
  double p5 = 0.0;  // 5th and 95th percentiles, linear between closest ranks
  double p95 = 0.0;
  double min = 0.0;
  double max = 0.0;
  // mean ± t(0.975, n − 1)·s/√n; NaN for fewer than two values.
  double mean_low = 0.0;
  double mean_high = 0.0;
};

// All fields NaN (counts aside) when no value is finite. Values are summed in
// the order given, so the same values give bit-identical summaries.
SampleSummary summarize(const std::vector<double>& values, double confidence = 0.95);

// The p-quantile (0 ≤ p ≤ 1) of ascending `sorted` values, interpolated
// linearly between closest ranks (Hyndman and Fan's type 7, as R and NumPy
// default to). Requires a non-empty input.
double percentile(const std::vector<double>& sorted, double p);

struct Proportion {
  std::size_t successes = 0;
  std::size_t trials = 0;
  double rate = 0.0;  // NaN for no trials
  double low = 0.0;   // Wilson score interval; [0, 1] for no trials
  double high = 0.0;
};

// Wilson's score interval: it stays inside [0, 1] and keeps near its nominal
// coverage at rates of 0 or 1 and at small n, where the normal interval fails.
Proportion wilson_interval(std::size_t successes, std::size_t trials, double confidence = 0.95);

}  // namespace driftlab
