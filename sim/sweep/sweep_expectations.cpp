// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_expectations.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "estimators/sample_summary.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

}  // namespace

double rate_detectable_80(double bound, bool below, std::size_t runs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (runs == 0) return nan;
  // The counts the gate calls missed: for a min, those whose whole interval lies below it.
  if (below) {
    long long k_missed = -1;
    for (std::size_t k = 0; k <= runs; ++k) {
      if (wilson_interval(k, runs).high < bound) k_missed = static_cast<long long>(k);
    }
    if (k_missed < 0) return nan;
    // P(K ≤ k_missed) falls as p rises: the p where it is 0.8.
    return std::min(bound, binomial_p_at_cdf(static_cast<std::size_t>(k_missed), runs, 0.8));
  }
  std::size_t k_missed = runs + 1;
  for (std::size_t k = runs + 1; k-- > 0;) {
    if (wilson_interval(k, runs).low > bound) k_missed = k;
  }
  if (k_missed > runs) return nan;
  if (k_missed == 0) return bound;  // every count is called missed
  // P(K ≥ k_missed) = 1 − P(K ≤ k_missed − 1) rises with p: the p where it is 0.8.
  return std::max(bound, binomial_p_at_cdf(k_missed - 1, runs, 0.2));
}

double mean_detectable_80(double bound, bool below, double sd, std::size_t runs) {
  if (runs < 2 || !std::isfinite(sd)) return std::numeric_limits<double>::quiet_NaN();
  const double df = static_cast<double>(runs) - 1.0;
  const double departure = (student_t_quantile(0.975, df) + student_t_quantile(0.8, df)) * sd / std::sqrt(static_cast<double>(runs));
  return below ? bound - departure : bound + departure;
}

std::string SweepExpectationOutcome::describe() const {
  std::ostringstream out;
  out << (passed ? "PASSED " : "FAILED ") << expectation.name();
  if (!combination_text.empty()) out << " [" << combination_text << "]";
  out << " = " << number(value);
  if (std::isfinite(low)) out << " [" << number(low) << ", " << number(high) << "]";
  out << " (" << interval << ")";
  const SweepExpectation& e = expectation;
  if (e.kind == SweepExpectation::Kind::kNeesConsistent) {
    out << (passed ? ": the runs' NEES over time, averaged, is inside the band" : ": the runs' NEES over time, averaged, is outside the band");
  } else if (interval == "as measured") {
    out << ", expected";
    if (e.min) out << " >= " << number(*e.min);
    if (e.min && e.max) out << " and";
    if (e.max) out << " <= " << number(*e.max);
  } else if (passed && (e.prove || outcome_decided(*this))) {
    out << ": the whole interval lies";
    if (e.min) out << " at or above " << number(*e.min);
    if (e.min && e.max) out << " and";
    if (e.max) out << " at or below " << number(*e.max);
    out << " (shown)";
  } else if (passed) {
    out << ": the interval reaches";
    if (e.min) out << " >= " << number(*e.min);
    if (e.min && e.max) out << " and";
    if (e.max) out << " <= " << number(*e.max);
  } else if (e.prove && std::isfinite(value) && !(e.min && high < *e.min) && !(e.max && low > *e.max)) {
    out << ": not shown (prove: the whole interval must lie";
    if (e.min) out << " at or above " << number(*e.min);
    if (e.max) out << (e.min ? " and" : "") << " at or below " << number(*e.max);
    out << ")";
  } else if (e.min && high < *e.min) {
    out << ": the whole interval lies below " << number(*e.min);
  } else if (e.max && low > *e.max) {
    out << ": the whole interval lies above " << number(*e.max);
  } else {
    out << ": no value";
  }
  if (std::isfinite(detectable_80)) {
    out << "; 80% sure to catch a " << (interval.rfind("t ", 0) == 0 ? "mean" : "rate") << (e.min ? " below " : " above ") << number(detectable_80);
  }
  out << " (" << format_position(e.where) << ")";
  return out.str();
}

bool outcome_decided(const SweepExpectationOutcome& o) {
  const SweepExpectation& e = o.expectation;
  if (e.kind == SweepExpectation::Kind::kNeesConsistent || o.interval == "as measured") return true;
  if (!std::isfinite(o.low) || !std::isfinite(o.high)) return false;
  const bool missed = (e.min && o.high < *e.min) || (e.max && o.low > *e.max);
  const bool shown = (!e.min || o.low >= *e.min) && (!e.max || o.high <= *e.max);
  return missed || shown;
}

namespace {

// A rate's or a mean's value and interval at `confidence`.
void measure_rate(const Proportion& p, double confidence, const std::string& level, SweepExpectationOutcome* o) {
  o->value = p.rate;
  o->low = p.low;
  o->high = p.high;
  o->interval = "Wilson 95%";
  if (confidence != 0.95) {
    const Proportion q = wilson_interval(p.successes, p.trials, confidence);
    o->low = q.low, o->high = q.high;
    o->interval = "Wilson " + level;
  }
}

void measure_mean(const SampleSummary& s, double confidence, const std::string& level, SweepExpectationOutcome* o) {
  o->value = s.mean;
  o->low = s.mean_low;
  o->high = s.mean_high;
  o->interval = "t 95%";
  if (confidence != 0.95 && s.count >= 2) {
    const double half = student_t_quantile(0.5 + 0.5 * confidence, static_cast<double>(s.count) - 1.0) * s.standard_deviation /
                        std::sqrt(static_cast<double>(s.count));
    o->low = s.mean - half, o->high = s.mean + half;
    o->interval = "t " + level;
  }
}

// The outcome of one bound on one combination's estimator.
SweepExpectationOutcome judge(const SweepExpectation& e, const EstimatorAggregate& a, double confidence) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  char level[32];
  std::snprintf(level, sizeof level, "%.4g%%", 100.0 * confidence);
  SweepExpectationOutcome o;
  o.expectation = e;
  o.value = o.low = o.high = o.detectable_80 = nan;
  const double bound = e.min ? *e.min : e.max.value_or(nan);
  switch (e.kind) {
    case SweepExpectation::Kind::kSuccessRate:
    case SweepExpectation::Kind::kConvergedRate: {
      const Proportion& p = e.kind == SweepExpectation::Kind::kSuccessRate ? a.success : a.converged;
      measure_rate(p, confidence, level, &o);
      o.detectable_80 = rate_detectable_80(bound, e.min.has_value(), p.trials);
      break;
    }
    case SweepExpectation::Kind::kNeesConsistent:
      o.value = a.has_nees ? a.nees.mean : nan;
      o.low = a.nees.band_low;
      o.high = a.nees.band_high;
      o.interval = "chi-square 95% band, " + std::to_string(3 * a.nees.runs) + " dof";
      o.passed = a.nees.verdict == "consistent";
      return o;
    case SweepExpectation::Kind::kMetric:
      for (const MetricAggregate& m : a.metrics) {
        if (m.metric != e.metric) continue;
        const SampleSummary& s = m.summary;
        if (e.statistic == "mean") {
          measure_mean(s, confidence, level, &o);
          o.detectable_80 = mean_detectable_80(bound, e.min.has_value(), s.standard_deviation, s.count);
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
  // `prove`: the least favourable end instead.
  const double above = interval ? (e.prove ? o.low : o.high) : o.value;  // the most favourable end for a min
  const double below = interval ? (e.prove ? o.high : o.low) : o.value;  // ... for a max
  o.passed = std::isfinite(o.value) && (!e.min || above >= *e.min) && (!e.max || below <= *e.max);
  return o;
}

}  // namespace

std::vector<SweepExpectationOutcome> check_sweep_expectations(const std::vector<SweepExpectation>& expectations,
                                                              const std::vector<CombinationAggregate>& combinations,
                                                              double confidence) {
  std::vector<SweepExpectationOutcome> outcomes;
  for (const CombinationAggregate& c : combinations) {
    std::string text;
    for (const ScenarioOverride& o : c.values) text += (text.empty() ? "" : ", ") + o.describe();
    for (const SweepExpectation& e : expectations) {
      for (const auto& a : c.estimators) {
        if (a.name != e.estimator) continue;  // load_scenario checked the names
        SweepExpectationOutcome o = judge(e, a, confidence);
        o.combination = c.index;
        o.combination_text = text;
        outcomes.push_back(o);
        break;
      }
    }
  }
  return outcomes;
}

}  // namespace driftlab
