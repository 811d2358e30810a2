// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_expectations.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace driftlab {

namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

}  // namespace

std::string SweepExpectationOutcome::describe() const {
  std::ostringstream out;
  out << (passed ? "PASSED " : "FAILED ") << expectation.name();
  if (!combination_text.empty()) out << " [" << combination_text << "]";
  out << " = " << number(value);
  if (std::isfinite(low)) out << " [" << number(low) << ", " << number(high) << "]";
  out << " (" << interval << ")";
  const SweepExpectation& e = expectation;
  if (e.kind == SweepExpectation::Kind::kNeesConsistent) {
    out << (passed ? ": inside the band" : ": outside the band");
  } else if (interval == "as measured") {
    out << ", expected";
    if (e.min) out << " >= " << number(*e.min);
    if (e.min && e.max) out << " and";
    if (e.max) out << " <= " << number(*e.max);
  } else if (passed) {
    out << ": the interval reaches";
    if (e.min) out << " >= " << number(*e.min);
    if (e.min && e.max) out << " and";
    if (e.max) out << " <= " << number(*e.max);
  } else if (e.min && high < *e.min) {
    out << ": the whole interval lies below " << number(*e.min);
  } else if (e.max && low > *e.max) {
    out << ": the whole interval lies above " << number(*e.max);
  } else {
    out << ": no value";
  }
  out << " (" << format_position(e.where) << ")";
  return out.str();
}

std::vector<SweepExpectationOutcome> check_sweep_expectations(const std::vector<SweepExpectation>& expectations,
                                                              const std::vector<CombinationAggregate>& combinations) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<SweepExpectationOutcome> outcomes;
  for (const CombinationAggregate& c : combinations) {
    std::string text;
    for (const ScenarioOverride& o : c.values) text += (text.empty() ? "" : ", ") + o.describe();
    for (const SweepExpectation& e : expectations) {
      SweepExpectationOutcome o;
      o.expectation = e;
      o.combination = c.index;
      o.combination_text = text;
      o.value = o.low = o.high = nan;
      const EstimatorAggregate* a = nullptr;
      for (const auto& candidate : c.estimators) {
        if (candidate.name == e.estimator) a = &candidate;
      }
      if (!a) continue;  // load_scenario checked the names
      switch (e.kind) {
        case SweepExpectation::Kind::kSuccessRate:
        case SweepExpectation::Kind::kConvergedRate: {
          const Proportion& p = e.kind == SweepExpectation::Kind::kSuccessRate ? a->success : a->converged;
          o.value = p.rate;
          o.low = p.low;
          o.high = p.high;
          o.interval = "Wilson 95%";
          break;
        }
        case SweepExpectation::Kind::kNeesConsistent:
          o.value = a->has_nees ? a->nees.mean : nan;
          o.low = a->nees.band_low;
          o.high = a->nees.band_high;
          o.interval = "chi-square 95% band, " + std::to_string(3 * a->nees.runs) + " dof";
          o.passed = a->nees.verdict == "consistent";
          outcomes.push_back(o);
          continue;
        case SweepExpectation::Kind::kMetric:
          for (const MetricAggregate& m : a->metrics) {
            if (m.metric != e.metric) continue;
            const SampleSummary& s = m.summary;
            if (e.statistic == "mean") {
              o.value = s.mean;
              o.low = s.mean_low;
              o.high = s.mean_high;
              o.interval = "t 95%";
            } else {
              o.value = e.statistic == "median" ? s.median : e.statistic == "p5" ? s.p5 : s.p95;
            }
          }
          if (o.interval.empty()) o.interval = "as measured";
          break;
      }
      // With an interval: missed only when it lies wholly beyond the bound.
      // Without one (a percentile, or a mean of one run): the value itself.
      const bool interval = std::isfinite(o.low) && std::isfinite(o.high);
      if (!interval && o.interval != "as measured") o.interval = "as measured";
      const double above = interval ? o.high : o.value;  // the most favourable end for a min
      const double below = interval ? o.low : o.value;   // ... for a max
      o.passed = std::isfinite(o.value) && (!e.min || above >= *e.min) && (!e.max || below <= *e.max);
      outcomes.push_back(o);
    }
  }
  return outcomes;
}

}  // namespace driftlab
