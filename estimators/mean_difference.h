// SPDX-License-Identifier: Apache-2.0
// Whether two sets of runs differ in a metric's mean: the change with its 95%
// interval and a two-sided p-value, by the paired t-test when the runs pair up
// (the same seeds before and after a change) and Welch's t-test otherwise.
#pragma once

#include <cstddef>
#include <vector>

namespace driftlab {

struct MeanDifference {
  bool paired = false;
  std::size_t count_a = 0;  // finite values (pairs, when paired) used
  std::size_t count_b = 0;
  double difference = 0.0;  // mean(b) − mean(a)
  double low = 0.0;         // confidence interval of the difference
  double high = 0.0;
  double p_value = 1.0;     // two-sided, for "no difference"
  double degrees_of_freedom = 0.0;
  double standard_error = 0.0;  // of the difference
};

// b[i] − a[i] over the pairs where both are finite; needs equal sizes and at
// least two such pairs, else throws std::invalid_argument. Identical pairs
// give difference 0 and p 1; a constant nonzero change gives p 0.
MeanDifference paired_mean_difference(const std::vector<double>& a, const std::vector<double>& b,
                                      double confidence = 0.95);

// Holm's step-down adjustment of a family of p-values, in their order: each
// the running maximum of (m − rank) · p over the p-values sorted up, at most
// 1. Rejecting those under α holds the chance of any false rejection to α.
std::vector<double> holm_adjusted(const std::vector<double>& p_values);

// Welch's unequal-variance test with the Welch–Satterthwaite degrees of
// freedom; needs two finite values on each side.
MeanDifference welch_mean_difference(const std::vector<double>& a, const std::vector<double>& b,
                                     double confidence = 0.95);

}  // namespace driftlab
