// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_aggregate.h"

#include <cmath>
#include <limits>

#include "estimators/statistics.h"
#include "estimators/trajectory_metrics.h"

namespace driftlab {

namespace {

std::size_t metric_index(const std::string& metric) {
  const auto& names = TrajectoryMetrics::names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == metric) return i;
  }
  return names.size();
}

std::string verdict(double mean, double low, double high) {
  if (std::isnan(mean)) return "";
  return mean > high ? "optimistic" : mean < low ? "pessimistic" : "consistent";
}

}  // namespace

NeesConsistency nees_consistency(const std::vector<double>& mean_nees, const std::vector<double>& final_nees) {
  NeesConsistency c;
  const SampleSummary mean = summarize(mean_nees), last = summarize(final_nees);
  // A run whose NEES is +∞ (a degenerate covariance) is the most optimistic there is: counted, never dropped.
  c.runs = mean.count + mean.infinite;
  if (c.runs == 0) return c;
  constexpr double kStateDimension = 3.0;
  const double n = static_cast<double>(c.runs);
  c.band_low = chi_square_quantile(0.025, kStateDimension * n) / n;
  c.band_high = chi_square_quantile(0.975, kStateDimension * n) / n;
  c.mean = mean.infinite > 0 ? std::numeric_limits<double>::infinity() : mean.mean;
  c.verdict = verdict(c.mean, c.band_low, c.band_high);
  // The final-NEES band has its own N when some runs ended without one.
  c.final_mean = last.infinite > 0 ? std::numeric_limits<double>::infinity() : last.mean;
  if (last.count + last.infinite > 0) {
    const double m = static_cast<double>(last.count + last.infinite);
    c.final_verdict = verdict(c.final_mean, chi_square_quantile(0.025, kStateDimension * m) / m,
                              chi_square_quantile(0.975, kStateDimension * m) / m);
  }
  return c;
}

std::vector<CombinationAggregate> aggregate_sweep(const SweepPlan& plan, const Scenario& scenario,
                                                  const std::vector<RunRecord>& records) {
  std::vector<CombinationAggregate> out;
  const auto& names = TrajectoryMetrics::names();
  for (std::size_t combination = 0; combination < plan.combination_count(); ++combination) {
    std::vector<const RunRecord*> runs;
    for (const RunRecord& r : records) {
      if (r.run.combination == combination) runs.push_back(&r);
    }
    if (runs.empty()) continue;  // another shard's
    CombinationAggregate c;
    c.index = combination;
    c.values = plan.grid_values(combination);
    c.runs = runs.size();
    std::size_t passed = 0;
    for (const RunRecord* r : runs) {
      c.errors += r->estimators.empty();
      c.tipped += r->status == "tipped";
      passed += r->passed;
    }
    c.passed = wilson_interval(passed, runs.size());
    for (std::size_t e = 0; e < scenario.estimators.size(); ++e) {
      EstimatorAggregate a;
      a.name = scenario.estimators[e].name;
      a.localizes = scenario.estimators[e].localizes;
      for (const auto& x : scenario.expectations) a.has_thresholds = a.has_thresholds || x.estimator == a.name;
      std::size_t successes = 0, converged = 0;
      std::vector<std::vector<double>> values(names.size());
      for (const RunRecord* r : runs) {
        if (!r->ok()) continue;  // errors and tipped runs count as failures, their metrics as nothing
        const EstimatorRecord& record = r->estimators.at(e);
        successes += record.thresholds_missed == 0;
        converged += record.metrics[metric_index("converged")] == 1.0;
        for (std::size_t m = 0; m < names.size(); ++m) values[m].push_back(record.metrics[m]);
      }
      a.success = wilson_interval(successes, runs.size());
      a.converged = wilson_interval(converged, runs.size());
      for (std::size_t m = 0; m < names.size(); ++m) {
        if (is_convergence_metric(names[m]) && !a.localizes) continue;
        MetricAggregate metric{names[m], summarize(values[m])};
        if (metric.summary.count + metric.summary.infinite > 0) a.metrics.push_back(metric);
      }
      a.nees = nees_consistency(values[metric_index("nees_mean")], values[metric_index("nees_final")]);
      a.has_nees = a.nees.runs > 0;
      c.estimators.push_back(a);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace driftlab
