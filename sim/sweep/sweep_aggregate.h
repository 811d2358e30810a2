// SPDX-License-Identifier: Apache-2.0
// A sweep's statistics, per grid combination and estimator: every metric's
// summary over the runs that finished (mean with its Student-t 95% interval,
// spread, median, 5th and 95th percentiles), success and convergence rates
// with Wilson intervals, and the NEES consistency test over the runs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "estimators/sample_summary.h"
#include "sim/run/scenario.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"

namespace driftlab {

// Bar-Shalom's NEES test over N runs of a 3-dof state: if the filter is
// consistent, N times the mean of N independent NEES values is χ²(3N), so the
// mean lies in [χ²⁻¹(0.025; 3N), χ²⁻¹(0.975; 3N)]/N with 95% probability.
// Applied to each run's final NEES (independent across runs, so the band is
// exact) and to each run's time-averaged NEES, whose verdict is the one
// reported: averaging over time shrinks the spread, so there the band is
// conservative (wider than the exact one; a filter it calls inconsistent is).
struct NeesConsistency {
  std::size_t runs = 0;  // runs with a finite NEES
  double band_low = 0.0;
  double band_high = 0.0;
  double mean = 0.0;        // of the runs' time-averaged NEES
  double final_mean = 0.0;  // of the runs' final NEES
  std::string verdict;      // "consistent", "optimistic" (above the band: covariance too small) or "pessimistic"
  std::string final_verdict;
};

struct MetricAggregate {
  std::string metric;
  SampleSummary summary;
};

struct EstimatorAggregate {
  std::string name;
  bool has_thresholds = false;  // has `expect:` bounds, so success_rate means something
  bool localizes = false;
  Proportion success;    // runs that finished with every `expect:` bound of this estimator held
  Proportion converged;  // localizes: runs whose estimate converged
  bool has_nees = false;
  NeesConsistency nees;
  std::vector<MetricAggregate> metrics;  // those with at least one finite value, in names() order
};

struct CombinationAggregate {
  std::size_t index = 0;
  std::vector<ScenarioOverride> values;  // the grid's values
  std::size_t runs = 0;
  std::size_t errors = 0;   // runs with no result
  std::size_t tipped = 0;
  Proportion passed;        // runs with status ok and every `expect:` bound held
  std::vector<EstimatorAggregate> estimators;
};

NeesConsistency nees_consistency(const std::vector<double>& mean_nees, const std::vector<double>& final_nees);

// `records` in run order, all of the plan's runs (or all of one shard's).
std::vector<CombinationAggregate> aggregate_sweep(const SweepPlan& plan, const Scenario& scenario,
                                                  const std::vector<RunRecord>& records);

}  // namespace driftlab
