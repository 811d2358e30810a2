// SPDX-License-Identifier: Apache-2.0
// driftlab sweep, merge and compare end to end, through the command line.
#include <filesystem>
#include <iostream>
#include <regex>
#include <sstream>
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "sim/config/json_text.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// The quickstart square, cut to 20 s: a run takes a few hundredths of a second.
const std::string kShort = source_path("scenarios/quickstart.yaml") + " --set duration_s=20";

std::string line_of(const std::string& text, std::size_t index) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < index; ++i) start = text.find('\n', start) + 1;
  return text.substr(start, text.find('\n', start) - start);
}

std::string cell(const std::string& row, std::size_t index) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < index; ++i) start = row.find(',', start) + 1;
  return row.substr(start, row.find(',', start) - start);
}

// quickstart.yaml's text, its world and robot at absolute paths so that it
// may be written anywhere, and without its own expect_compare block.
std::string quickstart_text_elsewhere() {
  std::string scenario = read_file(source_path("scenarios/quickstart.yaml"));
  for (const char* key : {"world: ../", "robot: ../"}) scenario.replace(scenario.find(key), 10, std::string(key, 7) + source_path("") + "/");
  return scenario.substr(0, scenario.find("\n# The baseline gate")) + "\n";
}

TEST(SweepCommand, OutputsDoNotDependOnWorkersAndEachRowIsTheRunOfItsSeed) {
  TempDir dir;
  const CommandResult one = run_driftlab("sweep " + kShort + " --seeds 1..4 -j 1 --out " + dir.path("one"));
  ASSERT_EQ(one.exit_code, 0) << one.out;
  const CommandResult two = run_driftlab("sweep " + kShort + " --seeds 1..4 -j 2 --out " + dir.path("two"));
  ASSERT_EQ(two.exit_code, 0) << two.out;
  EXPECT_NE(two.out.find("sweep: 0/4 runs (0 running, 0%)"), std::string::npos) << "a plain line from the start off a terminal";
  EXPECT_NE(two.out.find("sweep: 4/4 runs (0 running, 100%), 0 missed, 0 errors"), std::string::npos) << two.out;
  EXPECT_EQ(read_file(dir.path("one/sweep.csv")), read_file(dir.path("two/sweep.csv")));
  EXPECT_EQ(read_file(dir.path("one/sweep.json")), read_file(dir.path("two/sweep.json")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("two.partial")));
  // Row 3 (seed 3) carries the hash `driftlab run --seed 3` prints.
  const std::string row = line_of(read_file(dir.path("two/sweep.csv")), 3);
  ASSERT_EQ(cell(row, 2), "3");
  const CommandResult run = run_driftlab("run " + kShort + " --seed 3 --out " + dir.path("run"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("hash " + cell(row, 6)), std::string::npos) << run.out << "\n" << row;
}

TEST(SweepCommand, ShardsMergeIntoExactlyWhatTheUnshardedSweepWrites) {
  TempDir dir;
  const std::string sweep = "sweep " + kShort + " --seeds 1..3 --grid encoders.wheel_noise_m2_per_m=1e-6,8e-6 -j 2";
  ASSERT_EQ(run_driftlab(sweep + " --out " + dir.path("whole") + " --junit " + dir.path("whole.xml")).exit_code, 0);
  for (const char* k : {"1", "2", "3"}) {
    const CommandResult shard = run_driftlab(sweep + " --shard " + std::string(k) + "/3 --out " + dir.path(std::string("shard") + k));
    ASSERT_EQ(shard.exit_code, 0) << shard.out;
  }
  const CommandResult partial = run_driftlab("merge " + dir.path("shard1") + " " + dir.path("shard3"));
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.out.find("shard(s) 2 of 3 missing"), std::string::npos) << partial.out;
  const CommandResult merged = run_driftlab("merge " + dir.path("shard3") + " " + dir.path("shard1") + " " +
                                            dir.path("shard2") + " --out " + dir.path("merged") + " --junit " +
                                            dir.path("merged.xml"));
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  for (const char* file : {"sweep.json", "sweep.csv"}) {
    EXPECT_EQ(read_file(dir.path(std::string("whole/") + file)), read_file(dir.path(std::string("merged/") + file))) << file;
  }
  // The JUnit files agree but for the wall times, which a merge does not have.
  const auto without_times = [](const std::string& xml) { return std::regex_replace(xml, std::regex(" time=\"[0-9.]+\""), ""); };
  EXPECT_EQ(without_times(read_file(dir.path("whole.xml"))), without_times(read_file(dir.path("merged.xml"))));
  EXPECT_NE(read_file(dir.path("whole.xml")).find("<testcase classname=\"quickstart.runs\" name=\"seed 1"), std::string::npos);
  EXPECT_NE(read_file(dir.path("shard2/sweep.json")).find("\"shard\": \"2/3\""), std::string::npos);
}

TEST(SweepCommand, ResumeKeepsFinishedRunsAndRunsTheRestAndTheErrorsAgain) {
  TempDir dir;
  const std::string sweep = "sweep " + kShort + " --seeds 1..3 -j 2 --out " + dir.path("s");
  ASSERT_EQ(run_driftlab(sweep).exit_code, 0);
  const std::string csv = read_file(dir.path("s/sweep.csv"));
  const std::string json = read_file(dir.path("s/sweep.json"));
  // An interrupted sweep: run 0 finished (its ATE marked 12345 to tell it
  // apart), run 1 ended in an error, run 2 never started.
  const std::string plan = json_line(JsonValue::parse(json).at("plan"));
  const std::string kept = line_of(csv, 1);
  const std::string marked = kept.substr(0, kept.find(",", kept.find("ok,") + 40)) + ",12345" +
                             kept.substr(kept.find(",", kept.find(",", kept.find("ok,") + 40) + 1));
  std::filesystem::create_directories(dir.path("s.partial/records"));
  dir.write("s.partial/plan.json", plan + "\n");
  dir.write("s.partial/records/0.csv", "# wall_time_s 0.1\n" + marked + "\n");
  dir.write("s.partial/records/1.csv", "# wall_time_s 0.1\n1,0,2,error: the machine went away,0,0,,\n");
  const CommandResult resumed = run_driftlab(sweep + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("3 runs (1 resumed)"), std::string::npos) << resumed.out;
  const std::string after = read_file(dir.path("s/sweep.csv"));
  EXPECT_EQ(line_of(after, 1), marked);
  EXPECT_EQ(line_of(after, 2), line_of(csv, 2));
  EXPECT_EQ(line_of(after, 3), line_of(csv, 3));
  const CommandResult nothing = run_driftlab(sweep + " --resume");
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_NE(nothing.out.find("no interrupted sweep to resume here"), std::string::npos) << nothing.out;
}

TEST(SweepCommand, CheckExitsOneNamingTheBoundAndTheIntervalThatMissedIt) {
  TempDir dir;
  std::string text = read_file(source_path("scenarios/quickstart.yaml"));
  for (const std::string folder : {"worlds", "robots"}) {
    text.replace(text.find("../" + folder + "/"), 3 + folder.size() + 1, source_path(folder) + "/");
  }
  const std::string scenario = dir.write("gate.yaml", text +
                                                          "expect_sweep:\n"
                                                          "  seeds: 3\n"
                                                          "  dead_reckoning:\n"
                                                          "    success_rate: {min: 0.5}\n"
                                                          "    ate_rmse_m: {mean: {max: 1.0}, p95: {max: 2.0}}\n");
  const std::string sweep = "sweep " + scenario + " --set duration_s=20 -j 2 --check --junit " + dir.path("gate.xml");
  const CommandResult held = run_driftlab(sweep + " --out " + dir.path("held"));
  ASSERT_EQ(held.exit_code, 0) << held.out;
  EXPECT_NE(held.out.find("1 combination(s) x 3 seeds (1..3)"), std::string::npos) << "seeds from expect_sweep.seeds";
  EXPECT_NE(held.out.find("expect_sweep: 3 of 3 held"), std::string::npos) << held.out;
  const CommandResult missed =
      run_driftlab(sweep + " --set 'expect_sweep.dead_reckoning.ate_rmse_m={mean: {min: 0.5}}' --out " + dir.path("missed"));
  EXPECT_EQ(missed.exit_code, 1) << missed.out;
  EXPECT_NE(missed.out.find("FAILED dead_reckoning.ate_rmse_m.mean = "), std::string::npos) << missed.out;
  EXPECT_NE(missed.out.find("(t 95%): the whole interval lies below 0.5"), std::string::npos) << missed.out;
  EXPECT_NE(read_file(dir.path("gate.xml")).find("<failure message=\"FAILED dead_reckoning.ate_rmse_m.mean"),
            std::string::npos);
  const CommandResult none = run_driftlab("sweep " + kShort + " --seeds 1..2 --check --out " + dir.path("none"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.out.find("states no expect_sweep bounds to check"), std::string::npos) << none.out;
}

TEST(CompareCommand, FindsAWiderAxleAndNothingBetweenASweepAndItself) {
  TempDir dir;
  const std::string seeds = " --seeds 1..6 -j 2 --set duration_s=30";
  const std::string quickstart = source_path("scenarios/quickstart.yaml");
  ASSERT_EQ(run_driftlab("sweep " + quickstart + seeds + " --out " + dir.path("a")).exit_code, 0);
  ASSERT_EQ(run_driftlab("sweep " + quickstart + seeds + " --set robot_errors.wheel_separation_scale=1.02 --out " +
                         dir.path("b"))
                .exit_code,
            0);
  const CommandResult change = run_driftlab("compare " + dir.path("a") + " " + dir.path("b"));
  ASSERT_EQ(change.exit_code, 0) << change.out;
  std::string dr_ate;
  for (std::size_t i = 0; !line_of(change.out, i).empty(); ++i) {
    if (line_of(change.out, i).rfind("dead_reckoning   ate_rmse_m ", 0) == 0) dr_ate = line_of(change.out, i);
  }
  EXPECT_NE(dr_ate.find("higher"), std::string::npos) << change.out;
  const CommandResult same = run_driftlab("compare " + dir.path("a") + " " + dir.path("a"));
  EXPECT_NE(same.out.find("\n0 of "), std::string::npos) << same.out;
  ASSERT_EQ(run_driftlab("run " + quickstart + " --set duration_s=5 --out " + dir.path("run")).exit_code, 0);
  const CommandResult mixed = run_driftlab("compare " + dir.path("run") + " " + dir.path("a"));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.out.find("two run folders or two sweep folders"), std::string::npos) << mixed.out;
  const CommandResult runs = run_driftlab("compare " + dir.path("run") + " " + dir.path("run"));
  EXPECT_NE(runs.out.find("say nothing of significance"), std::string::npos) << runs.out;
}

// The shipped quickstart gate, over its default seeds 1-10: kR halved (an
// overconfident Gaussian) is caught; the unchanged filter on other seeds passes.
TEST(CompareCommand, QuickstartsGateCatchesAHalvedKrAndPassesFreshSeeds) {
  TempDir dir;
  const std::string quickstart = source_path("scenarios/quickstart.yaml");
  ASSERT_EQ(run_driftlab("-q sweep " + quickstart + " -j 2 --out " + dir.path("main")).exit_code, 0);
  const CommandResult halved = run_driftlab("sweep " + quickstart + " -j 2 --out " + dir.path("pr") +
                                            " --set estimators.gaussian.error_model.k_range_m2_per_m=4.79614e-07 --baseline " +
                                            dir.path("main") + " --check");
  EXPECT_EQ(halved.exit_code, 1) << halved.out;
  EXPECT_NE(halved.out.find("  FAILED gaussian.nees_mean rises at most 0.1: change +0.172"), std::string::npos) << halved.out;
  const CommandResult fresh = run_driftlab("sweep " + quickstart + " -j 2 --seeds 11..20 --out " + dir.path("fresh") + " --baseline " +
                                           dir.path("main") + " --check");
  EXPECT_EQ(fresh.exit_code, 0) << fresh.out;
  EXPECT_NE(fresh.out.find("(Welch, p "), std::string::npos) << fresh.out;
}

// --seeds auto: batches of the scenario's expect_sweep.seeds until every
// bound is decided at the split level, or the cap; the folder is the sweep of
// the seeds it ran.
TEST(SweepCommand, SeedsAutoRunsBatchesUntilEveryBoundIsDecided) {
  TempDir dir;
  std::string scenario = quickstart_text_elsewhere();
  dir.write("auto.yaml", scenario + "expect_sweep:\n  seeds: 5\n  dead_reckoning:\n    ate_rmse_m: {mean: {max: 0.2}}\n"
                                    "  gaussian:\n    success_rate: {min: 0.6}\n");
  const std::string sweep = "sweep " + dir.path("auto.yaml") + " --set duration_s=30 -j 2 --check --out ";
  const CommandResult decided = run_driftlab(sweep + dir.path("a") + " --seeds auto:40");
  EXPECT_EQ(decided.exit_code, 0) << decided.out;
  // 8 looks at most: each at 1 - 0.05/8. 15 of 15 successes is the first count whose interval clears 0.6.
  EXPECT_NE(decided.out.find("seeds 1..5: 1 of 2 bound(s) decided at 99.38% (look 1 of at most 8)"), std::string::npos) << decided.out;
  EXPECT_NE(decided.out.find("seeds 1..15: 2 of 2 bound(s) decided at 99.38% (look 3 of at most 8)"), std::string::npos) << decided.out;
  EXPECT_EQ(decided.out.find("seeds 1..20"), std::string::npos) << decided.out;
  EXPECT_NE(decided.out.find("PASSED gaussian.success_rate = 1 [0.6674, 1] (Wilson 99.38%): the whole interval lies at or above 0.6 (shown)"),
            std::string::npos)
      << decided.out;
  const JsonValue json = JsonValue::parse(read_file(dir.path("a/sweep.json")));
  EXPECT_EQ(json["plan"]["seeds"], "1..15");
  EXPECT_EQ(json["expect_sweep"][1]["judged_by"], "Wilson 99.38%");
  // The folder's rows are seeds 1..15 in order, as `sweep --seeds 1..15` writes them.
  ASSERT_EQ(run_driftlab("-q " + sweep + dir.path("b") + " --seeds 1..15").exit_code, 0);
  EXPECT_EQ(read_file(dir.path("a/sweep.csv")), read_file(dir.path("b/sweep.csv")));
  // A bound at the mean itself is never decided: the sweep stops at its cap.
  dir.write("close.yaml", scenario + "expect_sweep:\n  seeds: 5\n  dead_reckoning:\n    ate_rmse_m: {mean: {max: 0.034}}\n");
  const CommandResult capped = run_driftlab("sweep " + dir.path("close.yaml") + " --set duration_s=30 -j 2 --check --seeds auto:10 --out " +
                                            dir.path("c"));
  EXPECT_NE(capped.out.find("seeds 1..10: 0 of 1 bound(s) decided at 97.5% (look 2 of at most 2)"), std::string::npos) << capped.out;
  EXPECT_EQ(run_driftlab(sweep + dir.path("d") + " --seeds auto:1").exit_code, 2);
  const CommandResult with_bags = run_driftlab(sweep + dir.path("e") + " --seeds auto --bag");
  EXPECT_EQ(with_bags.exit_code, 2);
  EXPECT_NE(with_bags.out.find("--seeds auto runs its own batches: not with --shard, --resume, --restart, --baseline or --bag"),
            std::string::npos)
      << with_bags.out;
}

// A success rate compared run by run: every run of the candidate missing its
// bound is a drop of 1, failed against a margin of 0.05 however few the seeds.
TEST(CompareCommand, ASuccessRateThatDropsIsCaught) {
  TempDir dir;
  std::string scenario = quickstart_text_elsewhere();
  dir.write("rate.yaml", scenario + "expect_compare:\n  gaussian:\n    success_rate: {drop_at_most: 0.05}\n");
  const std::string sweep = "-q sweep " + dir.path("rate.yaml") + " --seeds 1..4 -j 2 --set duration_s=20";
  ASSERT_EQ(run_driftlab(sweep + " --out " + dir.path("main")).exit_code, 0);
  ASSERT_EQ(run_driftlab(sweep + " --set expect.gaussian.ate_rmse_m.max=0.001 --out " + dir.path("pr")).exit_code, 0);
  const CommandResult r = run_driftlab("compare " + dir.path("main") + " " + dir.path("pr") + " --check");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("  FAILED gaussian.success_rate drops at most 0.05: change -1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\ngaussian         success_rate "), std::string::npos) << "a row of the table: " << r.out;
  EXPECT_EQ(run_driftlab("compare " + dir.path("main") + " " + dir.path("main") + " --check").exit_code, 0);
  // On other seeds, a candidate whose runs are too short for an RPE has lost it: failed, never averaged away.
  dir.write("rpe.yaml", scenario + "expect_compare:\n  dead_reckoning:\n    rpe_trans_m_per_m: {rise_at_most: 1.0}\n");
  ASSERT_EQ(run_driftlab("-q sweep " + dir.path("rpe.yaml") + " --seeds 5..8 -j 2 --set duration_s=1 --out " + dir.path("short")).exit_code, 0);
  const CommandResult lost = run_driftlab("compare " + dir.path("main") + " " + dir.path("short") + " --check --expect " + dir.path("rpe.yaml"));
  EXPECT_EQ(lost.exit_code, 1) << lost.out;
  EXPECT_NE(lost.out.find("FAILED dead_reckoning.rpe_trans_m_per_m rises at most 1: beyond the margin: the candidate has no value on 4 of "
                          "its runs, and the baseline has one on every run"),
            std::string::npos)
      << lost.out;
}

// corridor_tracking_laser's shipped gate over its seeds 1-20: the likelihood
// field's σ doubled (0.2 to 0.4 m) doubles the field filter's ATE (6.3 to
// 12.5 mm) and grows its rotational drift by 24%, and is caught on both;
// the same filters with 20% fewer samples (400 for 500) move no metric
// beyond its noise, and the gate shows each change within its margin
// rather than raising a false alarm; and
// the unchanged filters on fresh seeds pass.
TEST(CompareCommand, TheLaserGateCatchesABroaderFieldAndPassesFewerSamples) {
  TempDir dir;
  const std::string laser = source_path("scenarios/corridor_tracking_laser.yaml");
  ASSERT_EQ(run_driftlab("-q sweep " + laser + " -j 2 --out " + dir.path("main")).exit_code, 0);
  const std::string against_main = " --baseline " + dir.path("main") + " --check";
  const CommandResult broader =
      run_driftlab("sweep " + laser + " -j 2 --set estimators.mcl.laser_model.sigma_hit_m=0.4 --out " + dir.path("sigma") + against_main);
  EXPECT_EQ(broader.exit_code, 1) << broader.out;
  EXPECT_NE(broader.out.find("  FAILED mcl.rpe_rot_rad_per_m rises at most 5%: change +0.001262"), std::string::npos) << broader.out;
  EXPECT_NE(broader.out.find("  FAILED mcl.ate_rmse_m rises at most 5%: change +0.006244"), std::string::npos) << broader.out;
  EXPECT_NE(broader.out.find("FAILED 2 of 4 expect_compare margin(s)"), std::string::npos) << broader.out;
  const CommandResult fewer = run_driftlab("sweep " + laser + " -j 2 --set estimators.mcl.count=400 --set estimators.mcl_beam.count=400 --out " +
                                           dir.path("fewer") + against_main);
  EXPECT_EQ(fewer.exit_code, 0) << fewer.out;
  EXPECT_NE(fewer.out.find("  PASSED mcl.rpe_rot_rad_per_m rises at most 5%: change +1.679e-05"), std::string::npos) << fewer.out;
  EXPECT_NE(fewer.out.find("within the margin (shown)"), std::string::npos) << fewer.out;
  EXPECT_NE(fewer.out.find("expect_compare: 4 of 4 held"), std::string::npos) << fewer.out;
  // The unchanged filters on seeds 21-40 (Welch's test, the seeds' luck uncancelled) pass too.
  const CommandResult fresh = run_driftlab("sweep " + laser + " -j 2 --seeds 21..40 --out " + dir.path("fresh") + against_main);
  EXPECT_EQ(fresh.exit_code, 0) << fresh.out;
  EXPECT_NE(fresh.out.find("(Welch, p "), std::string::npos) << fresh.out;
}

// A baseline kept from before degenerate_covariance_samples was a column
// still reads (that metric NaN) and compares against a sweep of today.
TEST(CompareCommand, ABaselineWithoutTheDegenerateCountStillCompares) {
  TempDir dir;
  const std::string sweep = "-q sweep " + source_path("scenarios/quickstart.yaml") + " --seeds 1..3 -j 2 --set duration_s=10 --out ";
  ASSERT_EQ(run_driftlab(sweep + dir.path("old")).exit_code, 0);
  ASSERT_EQ(run_driftlab(sweep + dir.path("new")).exit_code, 0);
  // The old folder's sweep.csv without the column, as an earlier driftlab wrote it.
  std::istringstream csv(read_file(dir.path("old/sweep.csv")));
  std::string line, old_csv;
  std::vector<bool> keep;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (keep.empty()) {
      for (const std::string& cell : cells) keep.push_back(cell.find(".degenerate_covariance_samples") == std::string::npos);
    }
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (keep[i]) kept += (kept.empty() ? "" : ",") + cells[i];
    }
    old_csv += kept + "\n";
  }
  ASSERT_LT(std::count(keep.begin(), keep.end(), true), static_cast<long>(keep.size()));
  dir.write("old/sweep.csv", old_csv);
  const CommandResult r = run_driftlab("compare " + dir.path("old") + " " + dir.path("new"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("gaussian         ate_rmse_m "), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\ngaussian +degenerate_covariance_samples +nan +0 +nan +\\(too few values to test\\)")))
      << "no value on the old side: " << r.out;
}

// The baseline gate's false alarms on real sweeps: the unchanged estimator on
// fresh seeds (40 pairs of disjoint 5-seed sweeps, Welch's test) against
// margins of zero, where the true change is exactly the margin, so each pair
// fails at most 5% of the time (Holm over its two margins). 2 failing pairs
// expected at most; 9 or more would have p < 3e-4 at a 5% rate.
TEST(BaselineFalseAlarms, AnUnchangedEstimatorOnFreshSeedsFailsNoMoreOftenThanTheLevel) {
  TempDir dir;
  dir.write("zero.yaml", quickstart_text_elsewhere() +
                             "expect_compare:\n  gaussian:\n    ate_rmse_m: {rise_at_most: 0}\n    nees_mean: {rise_at_most: 0}\n");
  const std::string sweep = "-q sweep " + dir.path("zero.yaml") + " -j 2 --set duration_s=20 --seeds ";
  int failed = 0;
  for (int pair = 0; pair < 40; ++pair) {
    const int first = 10 * pair + 1;
    const std::string a = dir.path("a" + std::to_string(pair)), b = dir.path("b" + std::to_string(pair));
    ASSERT_EQ(run_driftlab(sweep + std::to_string(first) + ".." + std::to_string(first + 4) + " --out " + a).exit_code, 0);
    ASSERT_EQ(run_driftlab(sweep + std::to_string(first + 5) + ".." + std::to_string(first + 9) + " --out " + b).exit_code, 0);
    const CommandResult r = run_driftlab("compare " + a + " " + b + " --check");
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
    failed += r.exit_code == 1;
  }
  std::cout << "[ figure ] " << failed << " of 40 fresh-seed pairs failed the zero margins\n";
  EXPECT_LT(failed, 9);
}

// One verdict: a missed bound is FAILED only where the command fails on it
// (--check, or --junit, whose report names it); unchecked, it is "missed (not checked)".
TEST(SweepCommand, AReportThatSaysFailedFailsTheCommand) {
  TempDir dir;
  std::string scenario = quickstart_text_elsewhere();
  // And every run misses a per-run bound, which its JUnit testcase names with its value.
  const std::string gaussian_ate = "    ate_rmse_m: {max: 0.30}\n    nees_mean";
  scenario.replace(scenario.find(gaussian_ate), gaussian_ate.size(), "    ate_rmse_m: {max: 0.001}\n    nees_mean");
  dir.write("missed.yaml", scenario + "expect_sweep:\n  dead_reckoning:\n    ate_rmse_m: {mean: {max: -1}}\n");
  const std::string sweep = "sweep " + dir.path("missed.yaml") + " --seeds 1..3 -j 2 --set duration_s=10 --out ";
  const CommandResult unchecked = run_driftlab(sweep + dir.path("a"));
  EXPECT_EQ(unchecked.exit_code, 0) << unchecked.out;
  EXPECT_NE(unchecked.out.find("missed (not checked): dead_reckoning.ate_rmse_m.mean = "), std::string::npos) << unchecked.out;
  EXPECT_EQ(unchecked.out.find("FAILED"), std::string::npos) << unchecked.out;
  const CommandResult reported = run_driftlab(sweep + dir.path("b") + " --junit " + dir.path("b.xml"));
  EXPECT_EQ(reported.exit_code, 1) << reported.out;
  EXPECT_NE(reported.out.find("FAILED dead_reckoning.ate_rmse_m.mean = "), std::string::npos) << reported.out;
  EXPECT_NE(reported.out.find("FAILED 1 of 1 expect_sweep bound(s) missed"), std::string::npos) << reported.out;
  const std::string junit = read_file(dir.path("b.xml"));
  EXPECT_NE(junit.find("expect_sweep\" tests=\"1\" failures=\"1\""), std::string::npos);
  EXPECT_TRUE(std::regex_search(junit, std::regex("<system-out>1 expect: threshold\\(s\\) missed: gaussian.ate_rmse_m = 0\\.[0-9]+, "
                                                  "expected &lt;= 0.001 \\([^)]*missed.yaml:85:17\\)\\. Reproduce: driftlab run ")))
      << junit;
  // A shard's bound is judged when the shards are merged: skipped in its JUnit, neither failed nor passed.
  const CommandResult shard = run_driftlab(sweep + dir.path("c") + " --shard 1/2 --junit " + dir.path("c.xml"));
  EXPECT_EQ(shard.exit_code, 0) << shard.out;
  const std::string shard_junit = read_file(dir.path("c.xml"));
  EXPECT_NE(shard_junit.find("expect_sweep\" tests=\"1\" failures=\"0\" errors=\"0\" skipped=\"1\""), std::string::npos) << shard_junit;
  EXPECT_NE(shard_junit.find("<skipped message=\"a shard is judged when the shards are merged (driftlab merge --check)\"/>"),
            std::string::npos)
      << shard_junit;
  EXPECT_EQ(shard_junit.find("<failure"), std::string::npos) << shard_junit;
}

// The baseline gate: a Gaussian pose made overconfident (its error model a
// quarter of the calibrated one) is failed against main's sweep, and main's
// sweep passes against itself, by `compare --check` and by `sweep --baseline`;
// both say it in their lines, their JUnit and their exit code.
TEST(CompareCommand, TheBaselineGateFailsAnOverconfidentGaussianAndPassesItself) {
  TempDir dir;
  std::string scenario = quickstart_text_elsewhere();  // its own margins left out, replaced by these
  dir.write("gated.yaml", scenario + "expect_compare:\n  gaussian:\n    nees_mean: {rise_at_most: 1.0}\n"
                                     "    ate_rmse_m: {worse_by_at_most: 10%}\n");
  const std::string gated = dir.path("gated.yaml");
  const std::string seeds = " --seeds 1..6 -j 2 --set duration_s=30";
  const std::string overconfident = " --set estimators.gaussian.error_model.k_range_m2_per_m=2.4e-7"
                                    " --set estimators.gaussian.error_model.k_turn_rad2_per_rad=1.4e-6"
                                    " --set estimators.gaussian.error_model.k_drift_rad2_per_m=8.8e-6";
  ASSERT_EQ(run_driftlab("-q sweep " + gated + seeds + " --out " + dir.path("main")).exit_code, 0);
  ASSERT_EQ(run_driftlab("-q sweep " + gated + seeds + overconfident + " --out " + dir.path("pr")).exit_code, 0);

  const CommandResult caught = run_driftlab("compare " + dir.path("main") + " " + dir.path("pr") + " --check --junit " + dir.path("c.xml"));
  EXPECT_EQ(caught.exit_code, 1) << caught.out;
  EXPECT_NE(caught.out.find("  FAILED gaussian.nees_mean rises at most 1: change +"), std::string::npos) << caught.out;
  EXPECT_NE(caught.out.find("  PASSED gaussian.ate_rmse_m rises at most 10%: change +0,"), std::string::npos) << caught.out;
  EXPECT_NE(caught.out.find("FAILED 1 of 2 expect_compare margin(s)"), std::string::npos) << caught.out;
  const std::string junit = read_file(dir.path("c.xml"));
  EXPECT_NE(junit.find("name=\"quickstart.expect_compare\" tests=\"3\" failures=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("name=\"gaussian.nees_mean rises at most 1\" time=\"0.000\"><failure message=\"gaussian.nees_mean"), std::string::npos)
      << junit;
  const JsonValue json = JsonValue::parse(run_driftlab("--json compare " + dir.path("main") + " " + dir.path("pr") + " --check").out);
  EXPECT_EQ(json["exit_code"], 1);
  ASSERT_EQ(json["comparison"]["margins"].size(), 2u);
  EXPECT_EQ(json["comparison"]["margins"][0]["margin"], "gaussian.nees_mean rises at most 1");
  EXPECT_EQ(json["comparison"]["margins"][0]["passed"], false);
  EXPECT_GT(json["comparison"]["rows"].size(), 20u);

  const CommandResult itself = run_driftlab("compare " + dir.path("main") + " " + dir.path("main") + " --check");
  EXPECT_EQ(itself.exit_code, 0) << itself.out;
  EXPECT_NE(itself.out.find("expect_compare: 2 of 2 held"), std::string::npos) << itself.out;
  const CommandResult unchecked = run_driftlab("compare " + dir.path("main") + " " + dir.path("pr"));
  EXPECT_EQ(unchecked.exit_code, 0);
  EXPECT_EQ(unchecked.out.find("FAILED"), std::string::npos) << "nothing is FAILED that does not fail: " << unchecked.out;

  // The same gate run by the sweep itself, its JUnit holding both suites.
  const CommandResult sweep_caught = run_driftlab("sweep " + gated + seeds + overconfident + " --out " + dir.path("pr2") + " --baseline " +
                                                  dir.path("main") + " --check --junit " + dir.path("s.xml"));
  EXPECT_EQ(sweep_caught.exit_code, 1) << sweep_caught.out;
  EXPECT_NE(read_file(dir.path("s.xml")).find("quickstart.expect_sweep"), std::string::npos);
  EXPECT_NE(read_file(dir.path("s.xml")).find("quickstart.expect_compare\" tests=\"3\" failures=\"1\""), std::string::npos);
  EXPECT_EQ(run_driftlab("sweep " + gated + seeds + " --out " + dir.path("main2") + " --baseline " + dir.path("main") + " --check").exit_code, 0);

  // Bad input: exit 2, before any run.
  for (const auto& [arguments, words] : std::vector<std::pair<std::string, std::string>>{
           {"compare " + dir.path("main") + " " + dir.path("pr") + " --check --expect " + source_path("scenarios/square_tile.yaml"),
            "states no expect_compare margins to check"},
           {"sweep " + gated + seeds + " --out " + dir.path("x") + " --baseline " + dir.path("main"), "is judged by --check: give it"},
           {"sweep " + gated + seeds + " --out " + dir.path("y") + " --baseline " + dir.path("none") + " --check", dir.path("none")}}) {
    const CommandResult bad = run_driftlab(arguments);
    EXPECT_EQ(bad.exit_code, 2) << arguments << ": " << bad.out;
    EXPECT_NE(bad.out.find(words), std::string::npos) << bad.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path("x")) || std::filesystem::exists(dir.path("y")));
  }
  dir.write("bad_margin.yaml", scenario + "expect_compare:\n  gaussian:\n    nees_mean: {worse_by_at_most: 1}\n");
  const CommandResult bad_margin = run_driftlab("compare " + dir.path("main") + " " + dir.path("pr") + " --check --expect " + dir.path("bad_margin.yaml"));
  EXPECT_EQ(bad_margin.exit_code, 2);
  EXPECT_NE(bad_margin.out.find("bad_margin.yaml:"), std::string::npos) << bad_margin.out;
  EXPECT_NE(bad_margin.out.find("a NEES is worse either way"), std::string::npos) << bad_margin.out;
}

}  // namespace
}  // namespace driftlab
