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

double rate_detectable_80(double bound, bool below, std::size_t runs, double confidence, bool prove) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (runs == 0) return nan;
  // The counts the gate fails: for a min, those whose whole interval lies
  // below it (with `prove`, whose interval reaches below it).
  const auto fails = [&](std::size_t k) {
    const Proportion p = wilson_interval(k, runs, confidence);
    return below ? (prove ? p.low < bound : p.high < bound) : (prove ? p.high > bound : p.low > bound);
  };
  if (below) {
    long long k_failed = -1;
    for (std::size_t k = 0; k <= runs; ++k) {
      if (fails(k)) k_failed = static_cast<long long>(k);
    }
    if (k_failed < 0) return nan;
    if (static_cast<std::size_t>(k_failed) == runs) return bound;  // every count fails
    // P(K ≤ k_failed) falls as p rises: the p where it is 0.8.
    return std::min(bound, binomial_p_at_cdf(static_cast<std::size_t>(k_failed), runs, 0.8));
  }
  std::size_t k_failed = runs + 1;
  for (std::size_t k = runs + 1; k-- > 0;) {
    if (fails(k)) k_failed = k;
  }
  if (k_failed > runs) return nan;
  if (k_failed == 0) return bound;  // every count fails
  // P(K ≥ k_failed) = 1 − P(K ≤ k_failed − 1) rises with p: the p where it is 0.8.
  return std::max(bound, binomial_p_at_cdf(k_failed - 1, runs, 0.2));
}

double mean_detectable_80(double bound, bool below, double sd, std::size_t runs, double confidence, bool prove) {
  if (runs < 2 || !std::isfinite(sd)) return std::numeric_limits<double>::quiet_NaN();
  // `prove` fails a mean at the bound itself (x̄ ± t_c·se straddles it) far
  // more often than 80%: every departure beyond it is caught.
  if (prove) return bound;
  const double df = static_cast<double>(runs) - 1.0;
  const double departure =
      (student_t_quantile(0.5 + 0.5 * confidence, df) + student_t_quantile(0.8, df)) * sd / std::sqrt(static_cast<double>(runs));
  return below ? bound - departure : bound + departure;
}

double percentile_share_detectable_80(double percentile_p, bool below, std::size_t runs) {
  if (runs == 0) return std::numeric_limits<double>::quiet_NaN();
  // percentile() interpolates between the sorted values at ⌊h⌋ and ⌊h⌋ + 1,
  // h = p·(n − 1): it lies above a max for certain once the value at ⌊h⌋
  // does, that is once n − ⌊h⌋ runs do; below a min once the value at
  // ⌈h⌉ does, that is once ⌈h⌉ + 1 runs do.
  const double rank = percentile_p * static_cast<double>(runs - 1);
  const std::size_t beyond = below ? static_cast<std::size_t>(std::ceil(rank)) + 1 : runs - static_cast<std::size_t>(std::floor(rank));
  // P(K ≥ beyond) = 0.8 for K ~ Binomial(runs, share).
  return binomial_p_at_cdf(beyond - 1, runs, 0.2);
}

NeesBandPower nees_band_detectable_80(std::size_t runs) {
  NeesBandPower power;
  if (runs == 0) return power;
  // The band's model: each run's NEES χ²(3), their sum χ²(3N). A covariance
  // c times too small scales the sum by c; it leaves the band above with
  // probability 0.8 at c = χ²(0.975) / χ²(0.2), below at χ²(0.025) / χ²(0.8).
  constexpr double kStateDimension = 3.0;
  const double dof = kStateDimension * static_cast<double>(runs);
  power.above = kStateDimension * chi_square_quantile(0.975, dof) / chi_square_quantile(0.2, dof);
  power.below = kStateDimension * chi_square_quantile(0.025, dof) / chi_square_quantile(0.8, dof);
  return power;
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
  } else if (infinite_runs > 0) {
    out << ": " << infinite_runs << " run(s) scored infinite (a degenerate covariance or an overflowing error)";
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
  if (e.kind == SweepExpectation::Kind::kNeesConsistent && std::isfinite(detectable_80)) {
    out << "; 80% sure to catch a NEES averaging above " << number(detectable_80) << " or below " << number(detectable_80_below);
  } else if (std::isfinite(detectable_80)) {
    out << "; 80% sure to catch a " << (interval.rfind("t ", 0) == 0 ? "mean" : "rate") << (e.min ? " below " : " above ") << number(detectable_80);
  } else if (std::isfinite(detectable_share_80)) {
    out << "; 80% sure to catch it once " << number(100.0 * detectable_share_80) << "% of runs lie" << (e.min ? " below " : " above ")
        << number(e.min ? *e.min : *e.max);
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
  o.value = o.low = o.high = o.detectable_80 = o.detectable_80_below = o.detectable_share_80 = nan;
  const double bound = e.min ? *e.min : e.max.value_or(nan);
  switch (e.kind) {
    case SweepExpectation::Kind::kSuccessRate:
    case SweepExpectation::Kind::kConvergedRate: {
      const Proportion& p = e.kind == SweepExpectation::Kind::kSuccessRate ? a.success : a.converged;
      measure_rate(p, confidence, level, &o);
      o.detectable_80 = rate_detectable_80(bound, e.min.has_value(), p.trials, confidence, e.prove);
      break;
    }
    case SweepExpectation::Kind::kNeesConsistent:
      o.value = a.has_nees ? a.nees.mean : nan;
      o.low = a.nees.band_low;
      o.high = a.nees.band_high;
      o.interval = "chi-square 95% band, " + std::to_string(3 * a.nees.runs) + " dof";
      o.passed = a.nees.verdict == "consistent";
      if (a.has_nees) {
        const NeesBandPower power = nees_band_detectable_80(a.nees.runs);
        o.detectable_80 = power.above;
        o.detectable_80_below = power.below;
      }
      return o;
    case SweepExpectation::Kind::kMetric:
      for (const MetricAggregate& m : a.metrics) {
        if (m.metric != e.metric) continue;
        const SampleSummary& s = m.summary;
        o.infinite_runs = s.infinite;
        if (s.infinite > 0) break;  // judged below: a bound never passes over a worst-case score
        if (e.statistic == "mean") {
          measure_mean(s, confidence, level, &o);
          o.detectable_80 = mean_detectable_80(bound, e.min.has_value(), s.standard_deviation, s.count, confidence, e.prove);
        } else {
          o.value = e.statistic == "median" ? s.median : e.statistic == "p5" ? s.p5 : s.p95;
          const double p = e.statistic == "median" ? 0.5 : e.statistic == "p5" ? 0.05 : 0.95;
          o.detectable_share_80 = percentile_share_detectable_80(p, e.min.has_value(), s.count);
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
  if (o.infinite_runs > 0) o.value = std::numeric_limits<double>::infinity(), o.passed = false;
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
