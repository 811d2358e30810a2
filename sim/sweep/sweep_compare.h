// SPDX-License-Identifier: Apache-2.0
// `driftlab compare A B`: each metric's change from A to B, for judging a
// change to an estimator. Two sweeps: per grid combination, estimator and
// metric, the change of the mean with its 95% interval and p-value (paired
// t-test over the seeds both finished when both swept the same seeds,
// Welch's otherwise), significant when
// it survives Holm's correction for the number of comparisons at 5%. Two run
// folders: the changes alone, since one run each says nothing of significance.
#pragma once

#include <string>
#include <vector>

#include "estimators/mean_difference.h"

namespace driftlab {

struct MetricComparison {
  std::string combination;  // grid values, empty without a grid
  std::string estimator;
  std::string metric;
  double mean_a = 0.0;
  double mean_b = 0.0;
  bool tested = false;      // sweeps with two or more finite values a side
  MeanDifference change;    // when tested
  double holm_p = 1.0;      // Holm-adjusted p-value
  bool significant = false; // holm_p < 0.05
};

struct Comparison {
  bool sweeps = false;  // else two run folders
  std::vector<MetricComparison> metrics;
  std::vector<std::string> notes;  // what was left out and why
  std::string report() const;      // the table the command prints
};

// A and B are both run folders (metrics.json) or both sweep folders
// (sweep.json and sweep.csv); throws ConfigError otherwise.
Comparison compare_folders(const std::string& a, const std::string& b);

}  // namespace driftlab
