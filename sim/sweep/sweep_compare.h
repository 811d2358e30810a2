// SPDX-License-Identifier: Apache-2.0
// `driftlab compare A B`: each metric's change from A to B, for judging a
// change to an estimator. Two sweeps: per grid combination, estimator and
// metric, the change of the mean with its 95% interval and p-value (paired
// t-test over the seeds both finished when both swept the same seeds,
// Welch's otherwise), significant when
// it survives Holm's correction for the number of comparisons at 5%. Two run
// folders: the changes alone, since one run each says nothing of significance.
// With --check, the candidate B is held to the margins of its scenario's
// `expect_compare:` (judge_margins): a regression CI can fail on.
#pragma once

#include <string>
#include <vector>

#include "sim/config/json_text.h"

#include "estimators/mean_difference.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

// Besides the per-run metrics, each run's success for an estimator (1 or 0),
// whose mean is its success rate.
inline constexpr char kSuccessRateMetric[] = "success_rate";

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
  // Seeds both swept where A has a finite value and B none (an error, or NaN):
  // what a candidate that breaks on some seeds would otherwise drop unseen.
  // Over other seeds: B's NaNs when A has none.
  std::size_t lost_in_b = 0;
  bool same_seeds = false;  // both swept the same seeds
};

// One margin of `expect_compare:` judged for one grid combination.
struct MarginJudgement {
  enum class Verdict {
    kWithin,      // shown within the margin: its one-sided 95% bound is inside
    kUndecided,   // neither shown within nor shown beyond
    kExceeded,    // shown beyond the margin (Holm-corrected p < 0.05), or values lost
    kNotJudged,   // too few values, or the metric is not in both sweeps
  };
  CompareMargin margin;
  std::string combination;
  Verdict verdict = Verdict::kNotJudged;
  double margin_abs = 0.0;   // in the metric's unit
  double change = 0.0;       // mean(B) − mean(A)
  double bound = 0.0;        // the one-sided 95% bound of the change, on the margin's side
  double p_exceeds = 1.0;    // one-sided, for "the change is within the margin"
  double holm_p = 1.0;
  bool paired = false;
  std::string why;           // for kNotJudged and lost values
  bool passed() const { return verdict == Verdict::kWithin || (verdict == Verdict::kUndecided && !margin.prove); }
  std::string verdict_text() const;  // "within (shown)", "exceeded", ...
  std::string text() const;          // the line a report prints, without PASSED/FAILED
};

struct Comparison {
  bool sweeps = false;  // else two run folders
  std::vector<MetricComparison> metrics;
  std::vector<std::string> notes;  // what was left out and why
  std::size_t errors_b = 0;        // B's runs that ended in an error
  std::vector<MarginJudgement> margins;  // judge_margins'
  std::string report() const;      // the table the command prints
  JsonValue json() const;          // its rows and judgements, for --json
  bool margins_hold() const;       // every margin passed and B has no error
};

// A and B are both run folders (metrics.json) or both sweep folders
// (sweep.json and sweep.csv); throws ConfigError otherwise.
Comparison compare_folders(const std::string& a, const std::string& b);

// Judges each margin for every grid combination of a comparison of sweeps:
// the change d of the mean in the margin's direction, its standard error
// (paired over the shared seeds, else Welch's), t = (d − margin) / se; the
// one-sided p-value for "d is within the margin", Holm-corrected across all
// the judgements at 5%. A relative margin is a fraction of A's mean.
void judge_margins(const std::vector<CompareMargin>& margins, Comparison* c);

// The JUnit report of the judgements: one testcase each, a failure for each that did not pass.
std::string comparison_junit(const Comparison& c, const std::string& name);
// Its <testsuite> alone, for a report of other suites (a sweep's expect_sweep).
std::string comparison_junit_suite(const Comparison& c, const std::string& name);

}  // namespace driftlab
