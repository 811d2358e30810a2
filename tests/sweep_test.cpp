// SPDX-License-Identifier: Apache-2.0
// The pieces of a sweep: its plan, overrides, rows, statistics and gate.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "estimators/sample_summary.h"
#include "estimators/statistics.h"

#include "sim/config/config_error.h"
#include "sim/estimator_types/samples_type.h"
#include "sim/run/scenario.h"
#include "sim/sweep/sweep_aggregate.h"
#include "sim/sweep/sweep_executor.h"
#include "sim/sweep/sweep_expectations.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;
using driftlab::testing::error_of;
using driftlab::testing::TempDir;

TEST(SweepPlan, SeedsReadAsRangesAndListsAndWriteBackTheSame) {
  const auto seeds = parse_seeds("1..3,7,10..11", "--seeds");
  EXPECT_EQ(seeds, (std::vector<std::uint64_t>{1, 2, 3, 7, 10, 11}));
  SweepPlan plan;
  plan.seeds = seeds;
  EXPECT_EQ(plan.seeds_text(), "1..3,7,10..11");
  EXPECT_EQ(parse_seeds("0", "--seeds"), std::vector<std::uint64_t>{0});
  EXPECT_EQ(error_of([] { parse_seeds("1..5,3", "--seeds"); }), "--seeds 1..5,3: seed 3 is given twice");
  EXPECT_EQ(error_of([] { parse_seeds("1..x", "--seeds"); }),
            "--seeds 1..x: expected seeds like 1..200 or 1,5,9 (whole numbers >= 0), got '1..x'");
  EXPECT_EQ(error_of([] { parse_seeds("-1", "--seeds"); }).find("got '-1'") != std::string::npos, true);
  EXPECT_EQ(error_of([] { parse_seeds("1..2000000", "--seeds"); }), "--seeds 1..2000000: more than 1000000 seeds");
}

TEST(SweepPlan, GridValuesSplitOutsideBracketsAndTheLastAxisVariesFastest) {
  SweepPlan plan;
  plan.seeds = {5, 6};
  plan.grid.push_back(parse_grid_axis("start={x: 1, y: 2},{x: 0}", "--grid"));
  plan.grid.push_back(parse_grid_axis("sonar.range_sigma_m=0.01,0.02,0.05", "--grid"));
  ASSERT_EQ(plan.grid[0].values, (std::vector<std::string>{"{x: 1, y: 2}", "{x: 0}"}));
  EXPECT_EQ(plan.combination_count(), 6u);
  EXPECT_EQ(plan.run_count(), 12u);
  const SweepRun run = plan.run(7);  // combination 3, second seed
  EXPECT_EQ(run.combination, 3u);
  EXPECT_EQ(run.seed, 6u);
  const auto values = plan.grid_values(3);
  EXPECT_EQ(values[0].value, "{x: 0}");
  EXPECT_EQ(values[1].value, "0.01");
  EXPECT_EQ(plan.grid_values(2)[1].value, "0.05");
  EXPECT_EQ(error_of([] { parse_grid_axis("duration_s=1,1", "--grid"); }), "--grid duration_s=1,1: the value '1' is given twice");
}

TEST(SweepPlan, ShardsCoverEveryRunExactlyOnceInBalancedSlices) {
  SweepPlan plan;
  for (std::uint64_t s = 1; s <= 50; ++s) plan.seeds.push_back(s);
  plan.grid.push_back({"duration_s", {"1", "2", "3"}});
  plan.shard_count = 7;
  std::vector<int> owners(plan.run_count(), 0);
  for (int k = 1; k <= 7; ++k) {
    plan.shard_index = k;
    std::size_t mine = 0;
    for (std::size_t run = 0; run < plan.run_count(); ++run) {
      if (plan.in_shard(run)) {
        ++owners[run];
        ++mine;
      }
    }
    EXPECT_GE(mine, 150u / 7);  // 21 or 22 of 150
    EXPECT_LE(mine, 150u / 7 + 1);
  }
  for (const int owner : owners) EXPECT_EQ(owner, 1);
  EXPECT_EQ(parse_shard("3/8", "--shard"), std::make_pair(3, 8));
  EXPECT_NE(error_of([] { parse_shard("0/8", "--shard"); }), "(no error)");
  EXPECT_NE(error_of([] { parse_shard("9/8", "--shard"); }), "(no error)");
}

TEST(ScenarioOverrides, ReplaceAddAndIndexBeforeValidation) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  const Scenario plain = load_scenario(file);
  const Scenario changed = load_scenario(
      file, {}, {parse_override("duration_s=12.5", "--set"), parse_override("commands.0.move=1.5", "--set"),
                 parse_override("sonar.range_sigma_m=0.05", "--set")});
  EXPECT_EQ(changed.duration_s, 12.5);
  EXPECT_NE(plain.duration_s, 12.5);
  EXPECT_EQ(changed.commands.at(0).translation->value, 1.5);
  EXPECT_EQ(changed.sonar.model.range_sigma_m, 0.05);  // a block the file lacks, added
}

// `key=null` removes a key, so its default applies again: office_global's
// fixed count gives way to KLD-adaptive counts without a copied scenario.
TEST(ScenarioOverrides, NullRemovesAKeySoItsDefaultApplies) {
  const std::string file = source_path("scenarios/office_global.yaml");
  const std::string kld_only = error_of([&] { load_scenario(file, {}, {parse_override("estimators.mcl.min_count=500", "--set")}); });
  EXPECT_NE(kld_only.find("count cannot be given with min_count and max_count"), std::string::npos) << kld_only;
  const Scenario kld = load_scenario(file, {}, {parse_override("estimators.mcl.count=null", "--set"),
                                                parse_override("estimators.mcl.min_count=500", "--set"),
                                                parse_override("estimators.mcl.max_count=10000", "--set")});
  EXPECT_EQ(kld.estimators.size(), load_scenario(file).estimators.size());
  const Scenario quick = load_scenario(source_path("scenarios/quickstart.yaml"), {},
                                       {parse_override("estimators.samples.count=~", "--set")});
  for (const EstimatorConfig& e : quick.estimators) {
    if (e.name == "samples") {
      EXPECT_EQ(e.settings_as<SamplesTypeSettings>()->samples.count, 1000u);  // the reference's default
    }
  }
  EXPECT_EQ(error_of([&] { load_scenario(file, {}, {parse_override("estimators.mcl.cont=null", "--set")}); }),
            file + ", --set estimators.mcl.cont=null: there is no key estimators.mcl.cont to remove");
  EXPECT_EQ(error_of([&] { load_scenario(file, {}, {parse_override("commands.0=null", "--set")}); }),
            file + ", --set commands.0=null: an entry of the list commands cannot be removed: set the whole list");
  EXPECT_EQ(error_of([&] { load_scenario(file, {}, {parse_override("duration_s=", "--set")}); }),
            file + ", --set duration_s=: give a value, or null to remove the key");
}

TEST(ScenarioOverrides, ABadValueNamesTheOverrideNotALineOfTheFile) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  EXPECT_EQ(error_of([&] { load_scenario(file, {}, {parse_override("duration_s=-3", "--set")}); }),
            file + ", --set duration_s=-3: duration_s must be > 0 and <= 604800, got -3");
  EXPECT_EQ(error_of([&] { load_scenario(file, {}, {parse_override("estimators.gaussian.colour=red", "--set")}); }),
            file + ", --set estimators.gaussian.colour=red: estimators.gaussian.colour is not a known key");
  // A check that sits at a line of the file still names the override that
  // made it fail (record.period_s no longer divides), not the line.
  EXPECT_EQ(error_of([&] {
              load_scenario(file, {}, {parse_override("duration_s=3", "--set"), parse_override("record.period_s=0.013", "--set")});
            }),
            file + ", --set record.period_s=0.013: record period_s must be a whole multiple of encoders.period_s (0.010000 s), "
                   "got 0.013000");
  EXPECT_EQ(error_of([] { parse_override("duration_s", "--set"); }), "--set duration_s: expected key=value");
  EXPECT_EQ(error_of([] { parse_override("seed=3", "--set"); }),
            "--set seed=3: the seed is not a scenario setting to override here: use --seed or --seeds");
  EXPECT_EQ(error_of([] { parse_override("a..b=3", "--set"); }),
            "--set a..b=3: the key must be dotted names (estimators.mcl.count), got 'a..b'");
}

RunRecord sample_record(const SweepPlan& plan, std::size_t index) {
  RunRecord r;
  r.run = plan.run(index);
  r.trajectory_hash = 0x0123456789abcdefULL;
  r.sim_time_s = 140.0;
  for (const char* name : {"dr", "kf"}) {
    EstimatorRecord e;
    e.name = name;
    for (std::size_t m = 0; m < TrajectoryMetrics::names().size(); ++m) e.metrics.push_back(0.1 * (m + 1) / 3.0);
    r.estimators.push_back(e);
  }
  r.estimators[1].metrics[7] = std::numeric_limits<double>::quiet_NaN();
  r.estimators[1].thresholds_missed = 2;
  r.thresholds_missed = 2;
  return r;
}

TEST(SweepRecord, ARowReadsBackToTheSameDoublesAndTheSameText) {
  SweepPlan plan;
  plan.seeds = {1, 2, 3};
  plan.grid.push_back({"start", {"{x: 1, y: 2}", "{x: 0}"}});
  const RunRecord r = sample_record(plan, 4);
  const std::string row = sweep_csv_row(plan, r);
  EXPECT_EQ(row.rfind("4,1,{x: 0},2,ok,0,2,0123456789abcdef,140,0,0.033333333333333333,", 0), 0u) << row;
  const RunRecord back = parse_sweep_csv_row(plan, {"dr", "kf"}, row, "sweep.csv", 5);
  EXPECT_EQ(back.run.seed, 2u);
  EXPECT_EQ(back.trajectory_hash, r.trajectory_hash);
  EXPECT_EQ(back.estimators[1].thresholds_missed, 2);
  EXPECT_TRUE(std::isnan(back.estimators[1].metrics[7]));
  for (std::size_t m = 0; m < r.estimators[0].metrics.size(); ++m) {
    EXPECT_EQ(back.estimators[0].metrics[m], r.estimators[0].metrics[m]);  // bit for bit
  }
  EXPECT_EQ(sweep_csv_row(plan, back), row);
  // An error's message keeps its commas and quotes, on one line.
  const RunRecord error = error_record(plan.run(0), "bad \"thing\", then\nmore");
  const std::string error_row = sweep_csv_row(plan, error);
  EXPECT_EQ(error_row, "0,0,\"{x: 1, y: 2}\",1,\"error: bad \"\"thing\"\", then more\",0,0,,");
  EXPECT_EQ(parse_sweep_csv_row(plan, {"dr", "kf"}, error_row, "sweep.csv", 2).status, "error: bad \"thing\", then more");
}

TEST(SweepRecord, ARowOfAnotherPlanIsRejectedWithItsCell) {
  SweepPlan plan;
  plan.seeds = {1, 2, 3};
  const std::string row = sweep_csv_row(plan, sample_record(plan, 1));
  SweepPlan other = plan;
  other.seeds = {1, 5, 6};
  EXPECT_EQ(error_of([&] { parse_sweep_csv_row(other, {"dr", "kf"}, row, "sweep.csv", 3); }),
            "sweep.csv:3:3: does not match the plan's seed of this run");
  EXPECT_EQ(error_of([&] { parse_sweep_csv_row(plan, {"dr"}, row, "sweep.csv", 3); }).substr(0, 30),
            "sweep.csv:3:1: expected 23 cel");
}

TEST(NeesConsistency, TheBandOfFiftyRunsAndItsThreeVerdicts) {
  const std::vector<double> three(50, 3.0), four(50, 4.0), two(50, 2.0);
  const NeesConsistency c = nees_consistency(three, four);
  EXPECT_EQ(c.runs, 50u);
  EXPECT_NEAR(c.band_low, 2.36, 0.005);  // χ²(150) quantiles / 50
  EXPECT_NEAR(c.band_high, 3.72, 0.005);
  EXPECT_EQ(c.verdict, "consistent");
  EXPECT_EQ(c.final_verdict, "optimistic");
  EXPECT_EQ(nees_consistency(two, two).verdict, "pessimistic");
}

// A sweep of 50 seeds where `successes` runs held their thresholds.
CombinationAggregate rate_sweep(std::size_t successes) {
  CombinationAggregate c;
  EstimatorAggregate a;
  a.name = "mcl";
  a.success = wilson_interval(successes, 50);
  a.metrics.push_back({"ate_rmse_m", summarize({0.01, 0.02, 0.03, 0.04})});
  c.estimators.push_back(a);
  return c;
}

// A gate's power, exactly: at the rate it states, the binomial puts 80% on
// the counts it calls missed; at that mean, 80% of seeded sweeps miss it.
TEST(SweepExpectations, EachGateStatesTheDepartureItCatches80PercentOfTheTime) {
  // min 0.9 over 20 runs: 15 of 20 is the most successes whose Wilson interval lies wholly below 0.9.
  EXPECT_LT(wilson_interval(15, 20).high, 0.9);
  EXPECT_GT(wilson_interval(16, 20).high, 0.9);
  const double p = rate_detectable_80(0.9, true, 20);
  double at_most_15 = 0.0, term = std::pow(1.0 - p, 20);  // P(K ≤ 15) for K ~ Binomial(20, p), term by term
  for (int k = 0; k <= 15; ++k) {
    at_most_15 += term;
    term *= (20.0 - k) / (k + 1.0) * p / (1.0 - p);
  }
  EXPECT_NEAR(at_most_15, 0.8, 1e-9) << p;
  EXPECT_NEAR(p, 0.6867, 5e-4);  // what office_global's 20 seeds can show of its 90%
  // A max on a rate, mirrored; no count of 3 runs can show a rate below 0.9 missed.
  EXPECT_NEAR(rate_detectable_80(0.1, false, 20), 1.0 - p, 1e-9);
  EXPECT_TRUE(std::isnan(rate_detectable_80(0.2, true, 3)));
  // A mean over 10 runs of spread 1: missed by the t interval 80% of the time
  // at the stated departure (0.995 above a max). Over 4000 seeded sweeps the
  // share is 0.78 to 0.81 (the t quantiles stand in for the noncentral t);
  // outside 0.75 to 0.85 has p < 1e-5.
  const double at = mean_detectable_80(0.0, false, 1.0, 10);
  EXPECT_NEAR(at, (student_t_quantile(0.975, 9) + student_t_quantile(0.8, 9)) / std::sqrt(10.0), 1e-12);
  RandomStream random(5, "power");
  int missed = 0;
  for (int r = 0; r < 4000; ++r) {
    std::vector<double> values;
    for (int i = 0; i < 10; ++i) values.push_back(random.normal(at, 1.0));
    missed += summarize(values).mean_low > 0.0;
  }
  EXPECT_GT(missed, 3000);
  EXPECT_LT(missed, 3400);
}

// The power of the other verdicts. A percentile, judged as measured: at the
// stated share of runs beyond its bound it fails at least 80% of the time,
// whatever the distribution (the count that makes it certain; interpolation
// can fail it sooner). The NEES band, under its own model (each run's NEES
// χ²(3) times the covariance's error): left at the stated averages 80% of the
// time. A sequential look's level widens each; `prove` catches any departure.
TEST(SweepExpectations, PercentilesTheNeesBandAndEachLooksLevelStateTheirPower) {
  // p95 of 20 runs: ⌊0.95 · 19⌋ = 18, so 2 runs above a max fail it for certain; P(K ≥ 2) = 0.8.
  const double share = percentile_share_detectable_80(0.95, false, 20);
  EXPECT_NEAR(1.0 - std::pow(1.0 - share, 20) - 20.0 * share * std::pow(1.0 - share, 19), 0.8, 1e-9) << share;
  EXPECT_NEAR(share, 0.1424, 5e-4);
  // A median of 5 below a min: ⌈2⌉ + 1 = 3 of 5 below it; the mirror of the same count above a max.
  EXPECT_NEAR(percentile_share_detectable_80(0.5, true, 5), percentile_share_detectable_80(0.5, false, 5), 1e-12);
  RandomStream random(11, "percentile power");
  int failed = 0;
  for (int r = 0; r < 4000; ++r) {
    std::vector<double> values;
    for (int i = 0; i < 20; ++i) values.push_back(random.uniform01());  // a share `share` lies above 1 − share
    std::sort(values.begin(), values.end());
    failed += percentile(values, 0.95) > 1.0 - share;
  }
  // At least 0.8 (3135 or fewer of 4000 has p < 1e-4 at 0.8); interpolation adds a little.
  EXPECT_GT(failed, 3135);
  EXPECT_LT(failed, 3500);

  const NeesBandPower nees = nees_band_detectable_80(10);
  EXPECT_NEAR(nees.above, 3.0 * chi_square_quantile(0.975, 30) / chi_square_quantile(0.2, 30), 1e-12);
  const double band_low = chi_square_quantile(0.025, 30) / 10.0, band_high = chi_square_quantile(0.975, 30) / 10.0;
  int above = 0, below = 0;
  for (int r = 0; r < 4000; ++r) {
    double sum_above = 0.0, sum_below = 0.0;
    for (int run = 0; run < 10; ++run) {
      double chi2 = 0.0;
      for (int d = 0; d < 3; ++d) chi2 += std::pow(random.normal(0.0, 1.0), 2);
      sum_above += nees.above / 3.0 * chi2;
      sum_below += nees.below / 3.0 * chi2;
    }
    above += sum_above / 10.0 > band_high;
    below += sum_below / 10.0 < band_low;
  }
  // 0.8 each: outside 3135 to 3265 has p < 1e-4.
  EXPECT_GT(above, 3135);
  EXPECT_LT(above, 3265);
  EXPECT_GT(below, 3135);
  EXPECT_LT(below, 3265);

  // A look at 99% needs a larger departure than one at 95%; `prove` fails at the bound itself.
  EXPECT_LT(rate_detectable_80(0.9, true, 40, 0.99), rate_detectable_80(0.9, true, 40, 0.95));
  EXPECT_NEAR(mean_detectable_80(0.0, false, 1.0, 10, 0.99), (student_t_quantile(0.995, 9) + student_t_quantile(0.8, 9)) / std::sqrt(10.0),
              1e-12);
  EXPECT_EQ(mean_detectable_80(0.5, false, 1.0, 10, 0.95, true), 0.5);
  // 20 of 20 is 0.839 at its low end: `min: 0.9, prove: true` fails every count of 20 runs.
  EXPECT_EQ(rate_detectable_80(0.9, true, 20, 0.95, true), 0.9);
}

// mcl's success rate at least `min`, stated at x.yaml:4:7.
SweepExpectation success_rate_at_least(double min) {
  SweepExpectation rate;
  rate.estimator = "mcl";
  rate.kind = SweepExpectation::Kind::kSuccessRate;
  rate.min = min;
  rate.where = {"x.yaml", 4, 7};
  return rate;
}

// prove: true passes only a bound the whole interval shows.
TEST(SweepExpectations, ProvePassesOnlyWhatTheIntervalShows) {
  SweepExpectation rate = success_rate_at_least(0.8);
  rate.prove = true;
  const auto straddles = check_sweep_expectations({rate}, {rate_sweep(43)});  // 0.86 [0.738, 0.930]
  EXPECT_FALSE(straddles[0].passed);
  EXPECT_NE(straddles[0].describe().find(": not shown (prove: the whole interval must lie at or above 0.8)"), std::string::npos)
      << straddles[0].describe();
  rate.min = 0.7;
  const auto shown = check_sweep_expectations({rate}, {rate_sweep(43)});
  EXPECT_TRUE(shown[0].passed);
  EXPECT_NE(shown[0].describe().find(": the whole interval lies at or above 0.7 (shown)"), std::string::npos) << shown[0].describe();
}

TEST(SweepExpectations, ABoundFailsOnlyWhenTheWholeIntervalLiesBeyondIt) {
  const SweepExpectation rate = success_rate_at_least(0.9);
  // 43/50 = 0.86 with Wilson [0.738, 0.930]: not shown to miss 0.9.
  const auto held = check_sweep_expectations({rate}, {rate_sweep(43)});
  ASSERT_EQ(held.size(), 1u);
  EXPECT_TRUE(held[0].passed) << held[0].describe();
  // 40/50 = 0.8 with Wilson [0.670, 0.888]: wholly below 0.9.
  const auto missed = check_sweep_expectations({rate}, {rate_sweep(40)});
  EXPECT_FALSE(missed[0].passed);
  EXPECT_EQ(missed[0].describe(),
            "FAILED mcl.success_rate = 0.8 [0.6696, 0.8876] (Wilson 95%): the whole interval lies below 0.9; 80% sure to catch a "
            "rate below 0.7586 (x.yaml:4:7)");
  // The mean 0.025 with t interval [0.0045, 0.0455]; a median as measured.
  SweepExpectation mean = rate;
  mean.kind = SweepExpectation::Kind::kMetric;
  mean.metric = "ate_rmse_m";
  mean.statistic = "mean";
  mean.min.reset();
  mean.max = 0.004;
  EXPECT_FALSE(check_sweep_expectations({mean}, {rate_sweep(50)})[0].passed);
  mean.max = 0.005;
  EXPECT_TRUE(check_sweep_expectations({mean}, {rate_sweep(50)})[0].passed);
  SweepExpectation median = mean;
  median.statistic = "median";
  median.max = 0.024;
  const auto measured = check_sweep_expectations({median}, {rate_sweep(50)});
  EXPECT_FALSE(measured[0].passed);
  EXPECT_EQ(measured[0].describe(),
            "FAILED mcl.ate_rmse_m.median = 0.025 (as measured), expected <= 0.024; 80% sure to catch it once 78.77% of runs lie above "
            "0.024 (x.yaml:4:7)");
  // A run that scored +∞ (a degenerate covariance) is never averaged away: a generous bound on any statistic fails.
  CombinationAggregate worst = rate_sweep(50);
  worst.estimators[0].metrics[0].summary = summarize({0.01, 0.02, std::numeric_limits<double>::infinity(), 0.04});
  for (const char* statistic : {"mean", "median", "p5"}) {
    SweepExpectation generous = mean;
    generous.statistic = statistic;
    generous.max = 100.0;
    const auto outcome = check_sweep_expectations({generous}, {worst});
    EXPECT_FALSE(outcome[0].passed) << statistic;
    EXPECT_NE(outcome[0].describe().find(": 1 run(s) scored infinite (a degenerate covariance or an overflowing error)"), std::string::npos)
        << outcome[0].describe();
  }
}

// The NEES test counts a run whose NEES is +∞ as what it is, the most
// optimistic there is, instead of calling the rest of the runs pessimistic.
TEST(SweepAggregate, ARunWhoseNeesIsInfiniteMakesTheFilterOptimistic) {
  const double inf = std::numeric_limits<double>::infinity();
  const NeesConsistency c = nees_consistency({0.5, 0.4, inf, 0.6}, {0.5, inf, 0.4, 0.6});
  EXPECT_EQ(c.runs, 4u);
  EXPECT_EQ(c.mean, inf);
  EXPECT_EQ(c.verdict, "optimistic");
  EXPECT_EQ(c.final_verdict, "optimistic");
  EXPECT_EQ(nees_consistency({0.5, 0.4, 0.6}, {0.5, 0.4, 0.6}).verdict, "pessimistic");
}

TEST(SweepAggregate, StatisticsPerCombinationWithFailuresCountedAndErrorsLeftOutOfMetrics) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  const Scenario scenario = load_scenario(file);
  SweepPlan plan;
  plan.scenario_file = file;
  plan.seeds = {1, 2, 3, 4};
  std::vector<RunRecord> records;
  for (std::size_t i = 0; i < 3; ++i) {
    RunRecord r;
    r.run = plan.run(i);
    for (const auto& config : scenario.estimators) {
      EstimatorRecord e{config.name, 0, std::vector<double>(TrajectoryMetrics::names().size(), 0.0)};
      e.metrics[0] = 0.1 * static_cast<double>(i + 1);  // ate_rmse_m 0.1, 0.2, 0.3
      r.estimators.push_back(e);
    }
    r.estimators[0].thresholds_missed = i == 2;
    r.passed = i != 2;
    records.push_back(r);
  }
  records.push_back(error_record(plan.run(3), "boom"));
  const auto combinations = aggregate_sweep(plan, scenario, records);
  ASSERT_EQ(combinations.size(), 1u);
  const CombinationAggregate& c = combinations[0];
  EXPECT_EQ(c.runs, 4u);
  EXPECT_EQ(c.errors, 1u);
  EXPECT_EQ(c.passed.successes, 2u);
  const EstimatorAggregate& dr = c.estimators[0];
  EXPECT_EQ(dr.success.successes, 2u);  // seed 3 missed a threshold, seed 4 has no result
  EXPECT_EQ(dr.success.trials, 4u);
  ASSERT_EQ(dr.metrics[0].metric, "ate_rmse_m");
  EXPECT_EQ(dr.metrics[0].summary.count, 3u);
  EXPECT_NEAR(dr.metrics[0].summary.mean, 0.2, 1e-15);
  EXPECT_NEAR(dr.metrics[0].summary.standard_deviation, 0.1, 1e-15);
}

TEST(SweepExecutor, AWorkerThatDiesCostsOnlyItsRunAndIsReplaced) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  const Scenario scenario = load_scenario(file);
  SweepPlan plan;
  plan.scenario_file = file;
  plan.seeds = {1, 2, 3, 4, 5, 6, 7};
  TempDir dir;
  SweepExecutionOptions options;
  options.workers = 2;
  options.records_dir = dir.path();
  std::set<std::size_t> done_counts;
  SweepProgress last;
  options.on_progress = [&](const SweepProgress& p) {
    if (p.total == 7) done_counts.insert(p.done);
    last = p;
  };
  // Stand-in runs: seed 2 kills its worker, seed 4 throws out of it, the
  // others succeed at once.
  options.run_one = [](const SweepRun& run, const Scenario& s, std::atomic<double>*) {
    if (run.seed == 2) ::raise(SIGKILL);  // no core file, unlike abort()
    if (run.seed == 4) throw std::runtime_error("lost");
    RunRecord r;
    r.run = run;
    r.passed = true;
    r.sim_time_s = 1.0;
    for (const auto& config : s.estimators) {
      r.estimators.push_back({config.name, 0, std::vector<double>(TrajectoryMetrics::names().size(), 0.5)});
    }
    return r;
  };
  const SweepExecution execution = execute_sweep(plan, {scenario}, options);
  ASSERT_EQ(execution.records.size(), 7u);
  // A report from the start (0 done) and after each of the 7 runs; the two
  // that died are errors, not missed thresholds.
  EXPECT_EQ(done_counts, (std::set<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(last.errors, 2u);
  EXPECT_EQ(last.missed, 0u);
  for (const RunRecord& r : execution.records) {
    if (r.run.seed == 2) {
      EXPECT_EQ(r.status, "error: the worker died of signal 9 (Killed)");
    } else if (r.run.seed == 4) {
      EXPECT_EQ(r.status, "error: the worker exited with status 3 and no record");
    } else {
      EXPECT_EQ(r.status, "ok") << r.run.seed;
      EXPECT_EQ(r.estimators.at(0).metrics.at(0), 0.5);
    }
  }
}

void marks_sigpipe(int) {}

// The worker pool gives back what it took on every path out: a throw in the
// coordinator (its progress callback's, after the first run finishes) while
// the other workers are mid-run leaves no process behind, not even a zombie,
// and the SIGPIPE handler the caller had.
TEST(SweepExecutor, AThrowMidSweepLeavesNoWorkerAndTheOldSigpipeHandler) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  const Scenario scenario = load_scenario(file);
  SweepPlan plan;
  plan.scenario_file = file;
  plan.seeds = {1, 2, 3, 4, 5, 6};
  TempDir dir;
  SweepExecutionOptions options;
  options.workers = 3;
  options.records_dir = dir.path();
  options.on_progress = [](const SweepProgress& p) {
    if (p.done >= 1) throw std::runtime_error("the coordinator gave up");
  };
  // Seed 1 finishes at once; every other run would never end.
  options.run_one = [](const SweepRun& run, const Scenario& s, std::atomic<double>*) {
    if (run.seed != 1) ::pause();
    RunRecord r;
    r.run = run;
    r.passed = true;
    for (const auto& config : s.estimators) {
      r.estimators.push_back({config.name, 0, std::vector<double>(TrajectoryMetrics::names().size(), 0.5)});
    }
    return r;
  };
  struct sigaction marker {}, before {};
  marker.sa_handler = marks_sigpipe;
  ASSERT_EQ(::sigaction(SIGPIPE, &marker, &before), 0);
  EXPECT_THROW(execute_sweep(plan, {scenario}, options), std::runtime_error);
  struct sigaction now {};
  ::sigaction(SIGPIPE, nullptr, &now);
  EXPECT_EQ(now.sa_handler, &marks_sigpipe);
  errno = 0;
  int status = 0;
  EXPECT_EQ(::waitpid(-1, &status, WNOHANG), -1) << "a worker outlived the sweep";
  EXPECT_EQ(errno, ECHILD);
  ::sigaction(SIGPIPE, &before, nullptr);
}

// Between finished runs the coordinator reports the runs in flight and how
// far their simulated time has come, read from the workers' shared slots.
// Each worker holds its run at half its simulated time until the coordinator
// has reported both halves, so no timing decides what the test sees.
TEST(SweepExecutor, ReportsTheRunsInFlightAndTheirSimulatedTimeBeforeAnyFinishes) {
  const std::string file = source_path("scenarios/quickstart.yaml");
  const Scenario scenario = load_scenario(file);
  SweepPlan plan;
  plan.scenario_file = file;
  plan.seeds = {1, 2};
  TempDir dir;
  std::filesystem::create_directories(dir.path("records"));
  const std::string released = dir.path("released");
  SweepExecutionOptions options;
  options.workers = 2;
  options.records_dir = dir.path("records");
  options.progress_interval_s = 0.01;
  options.run_one = [&](const SweepRun& run, const Scenario& s, std::atomic<double>* sim_time_s) {
    sim_time_s->store(0.5 * s.duration_s);
    // Bounded: a coordinator that never reports lets the run go after 60 s
    // and the expectations below fail instead of the test hanging.
    for (int i = 0; i < 60000 && !std::filesystem::exists(released); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    sim_time_s->store(s.duration_s);
    RunRecord r;
    r.run = run;
    r.status = "ok";
    r.passed = true;
    r.sim_time_s = s.duration_s;
    return r;
  };
  std::vector<SweepProgress> before_first;
  options.on_progress = [&](const SweepProgress& p) {
    if (p.done != 0) return;
    before_first.push_back(p);
    if (p.in_flight == 2 && p.in_flight_share == 1.0) std::ofstream(released) << "go\n";
  };
  const SweepExecution execution = execute_sweep(plan, {scenario}, options);
  ASSERT_EQ(execution.records.size(), 2u);
  ASSERT_GE(before_first.size(), 2u);
  EXPECT_EQ(before_first.front().in_flight, 0u);  // the first report comes before the workers start
  EXPECT_TRUE(std::filesystem::exists(released)) << "no report saw both runs at half their time";
  double most = 0.0;
  for (const SweepProgress& p : before_first) {
    EXPECT_LE(p.in_flight, 2u);
    EXPECT_GE(p.in_flight_share, 0.0);
    EXPECT_LE(p.in_flight_share, static_cast<double>(p.in_flight));
    EXPECT_GE(p.in_flight_share, most - 1e-12) << "progress went backwards";
    most = std::max(most, p.in_flight_share);
  }
}

// A real run keeps its slot at the simulated time it has reached: the whole
// scenario's once it is done.
TEST(SweepExecutor, ARunKeepsItsSlotAtTheSimulatedTimeReached) {
  const Scenario scenario = load_scenario(source_path("scenarios/quickstart.yaml"));
  SweepRun run;
  run.seed = 1;
  std::atomic<double> sim_time_s{0.0};
  const RunRecord record = run_sweep_run(run, scenario, &sim_time_s);
  EXPECT_EQ(record.status, "ok");
  EXPECT_NEAR(sim_time_s.load(), scenario.duration_s, 1e-9);
}

}  // namespace
}  // namespace driftlab
