// SPDX-License-Identifier: Apache-2.0
// The baseline gate's statistics (judge_margins), on seeded synthetic sweeps
// whose true change is known: a candidate exactly at its margin is failed no
// more often than the test's 5%, one clearly beyond it nearly always, one
// unchanged practically never; `prove` fails what is not shown within; a
// candidate that lost values on seeds the baseline scored is failed whatever
// its mean. Each rate is checked against a bound the binomial puts far out
// of reach of chance (stated at each), so the seeded test never flakes.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "sim/sweep/sweep_compare.h"

namespace driftlab {
namespace {

CompareMargin rise_at_most(double amount, bool prove = false) {
  CompareMargin m;
  m.estimator = "gaussian";
  m.metric = "ate_rmse_m";
  m.amount = amount;
  m.prove = prove;
  return m;
}

// A sweep of `seeds` paired values: the baseline's per-seed metric N(1, 0.2²)
// (the simulation's luck), the candidate's the same plus `change` plus
// N(0, 0.05²) of its own.
Comparison synthetic(RandomStream& random, int seeds, double change) {
  std::vector<double> a, b;
  for (int i = 0; i < seeds; ++i) {
    const double luck = random.normal(1.0, 0.2);
    a.push_back(luck);
    b.push_back(luck + change + random.normal(0.0, 0.05));
  }
  MetricComparison m;
  m.estimator = "gaussian";
  m.metric = "ate_rmse_m";
  m.mean_a = 1.0;  // a relative margin's base, not used by the absolute ones here
  m.mean_b = m.mean_a + change;
  m.change = paired_mean_difference(a, b);
  m.tested = true;
  m.same_seeds = true;
  Comparison c;
  c.sweeps = true;
  c.metrics.push_back(m);
  return c;
}

// Of `repetitions` candidates with this true change, how many the gate fails.
int failed(double change, const CompareMargin& margin, int repetitions, int seeds = 10) {
  RandomStream random(7, "compare_margins_" + std::to_string(change));
  int fails = 0;
  for (int r = 0; r < repetitions; ++r) {
    Comparison c = synthetic(random, seeds, change);
    judge_margins({margin}, &c);
    fails += !c.margins_hold();
  }
  return fails;
}

TEST(CompareMargins, FailAtTheMarginAsOftenAsTheTestsLevelAndBeyondItNearlyAlways) {
  const int n = 4000;
  // At the margin the one-sided test rejects with probability 5% exactly:
  // 200 of 4000 expected; 260 or more would happen by chance with p < 1e-5.
  const int at_margin = failed(0.05, rise_at_most(0.05), n);
  EXPECT_LT(at_margin, 260);
  EXPECT_GT(at_margin, 140);  // and no fewer than 140 (p < 1e-5): the test is not conservative either
  // Unchanged: the change is 0.05 inside its margin, about 3 standard errors (0.016): a fail in 10^3 at most.
  EXPECT_LT(failed(0.0, rise_at_most(0.05), n), 20);
  // Beyond by 0.06, 3.8 standard errors: power 96.4% (the noncentral t's, 9
  // degrees of freedom); below 95% of 4000 has p < 1e-4.
  EXPECT_GT(failed(0.11, rise_at_most(0.05), n), n * 95 / 100);
}

TEST(CompareMargins, ProveFailsWhatIsNotShownWithinAndAnyLostValueFails) {
  // Half the margin inside it, 1.6 standard errors: shown within about half the time.
  const int n = 2000;
  const int proven_fails = failed(0.025, rise_at_most(0.05, true), n);
  const int plain_fails = failed(0.025, rise_at_most(0.05, false), n);
  EXPECT_GT(proven_fails, n / 4);
  EXPECT_LT(proven_fails, 3 * n / 4);
  EXPECT_LT(plain_fails, n / 100);  // benefit of the doubt: a fail only when shown beyond
  // A drop margin, on the same data: a rise is never a drop.
  CompareMargin drop = rise_at_most(0.05);
  drop.rise = false;
  EXPECT_EQ(failed(0.5, drop, 200), 0);

  RandomStream random(3, "lost");
  Comparison c = synthetic(random, 10, 0.0);
  c.metrics[0].lost_in_b = 1;  // the candidate gave NaN, or no run, on a seed the baseline scored
  judge_margins({rise_at_most(0.05)}, &c);
  ASSERT_EQ(c.margins.size(), 1u);
  EXPECT_EQ(c.margins[0].verdict, MarginJudgement::Verdict::kExceeded);
  EXPECT_NE(c.margins[0].text().find("the candidate has no value on 1 seed(s) the baseline scored"), std::string::npos);
  // A margin on a metric neither sweep has, and errors in the candidate's runs: failed, never passed by default.
  Comparison none = synthetic(random, 10, 0.0);
  CompareMargin other = rise_at_most(0.05);
  other.metric = "nees_mean";
  judge_margins({other}, &none);
  EXPECT_FALSE(none.margins_hold());
  Comparison errors = synthetic(random, 10, 0.0);
  errors.errors_b = 2;
  judge_margins({rise_at_most(0.05)}, &errors);
  EXPECT_TRUE(errors.margins[0].passed());
  EXPECT_FALSE(errors.margins_hold());
}

TEST(CompareMargins, HolmCorrectsAcrossTheFamily) {
  // Ten margins at their boundary, each a 5% test: without a correction one
  // or more would fail 40% of the time; with Holm's, at most 5%. Over 1000
  // families: 50 expected at most; 80 or more has p < 1e-4.
  RandomStream random(11, "holm");
  int families_failed = 0;
  for (int r = 0; r < 1000; ++r) {
    Comparison c;
    c.sweeps = true;
    std::vector<CompareMargin> margins;
    for (int k = 0; k < 10; ++k) {
      Comparison one = synthetic(random, 10, 0.05);
      one.metrics[0].metric = "metric" + std::to_string(k);
      c.metrics.push_back(one.metrics[0]);
      CompareMargin m = rise_at_most(0.05);
      m.metric = one.metrics[0].metric;
      margins.push_back(m);
    }
    judge_margins(margins, &c);
    families_failed += !c.margins_hold();
  }
  EXPECT_LT(families_failed, 80);
}

}  // namespace
}  // namespace driftlab
