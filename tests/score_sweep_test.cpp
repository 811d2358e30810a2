// SPDX-License-Identifier: Apache-2.0
// `driftlab sweep --bag` and `driftlab score` of the sweep folder: its own
// bags score as the sweep did, and recordings of an estimator (one a run)
// are a sweep of their own, gated by expect_sweep, with a run that has none
// failing the score.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/sweep/sweep_folder.h"
#include "test_support.h"

namespace driftlab {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::run_driftlab;
using testing::source_path;
using testing::TempDir;

// Three seeds of quickstart, each also a bag.
std::string swept_with_bags(const TempDir& dir) {
  const std::string out = dir.path("sweep");
  const CommandResult swept = run_driftlab("-q sweep " + source_path("scenarios/quickstart.yaml") + " --seeds 1..3 -j 2 --bag --out " + out);
  EXPECT_EQ(swept.exit_code, 0) << swept.out;
  return out;
}

TEST(ScoreSweep, ASweepsBagsScoreAsTheSweepDid) {
  TempDir dir;
  const std::string sweep = swept_with_bags(dir);
  for (const char* bag : {"seed1.bag", "seed2.bag", "seed3.bag"}) EXPECT_TRUE(fs::is_regular_file(sweep + "/bags/" + bag)) << bag;
  const CommandResult scored = run_driftlab("score " + sweep + " --out " + dir.path("scored"));
  ASSERT_EQ(scored.exit_code, 0) << scored.out;
  const SweepFolderContents a = read_sweep_folder(sweep), b = read_sweep_folder(dir.path("scored"));
  ASSERT_EQ(a.records.size(), 3u);
  ASSERT_EQ(b.records.size(), 3u);
  EXPECT_EQ(b.estimator_names, a.estimator_names);
  for (std::size_t r = 0; r < 3; ++r) {
    ASSERT_EQ(b.records[r].estimators.size(), a.records[r].estimators.size());
    EXPECT_EQ(b.records[r].trajectory_hash, a.records[r].trajectory_hash);
    for (std::size_t e = 0; e < a.records[r].estimators.size(); ++e) {
      const auto& x = a.records[r].estimators[e].metrics;
      const auto& y = b.records[r].estimators[e].metrics;
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t m = 0; m < x.size(); ++m) {
        if (std::isnan(x[m])) {
          EXPECT_TRUE(std::isnan(y[m])) << r << " " << a.estimator_names[e] << " " << m;
        } else {
          EXPECT_NEAR(y[m], x[m], 1e-12 * std::max(1.0, std::abs(x[m]))) << r << " " << a.estimator_names[e] << " " << m;
        }
      }
    }
  }
  // The scenario the bags came from is a bounds file: its own expect: and expect_sweep:.
  const CommandResult gated =
      run_driftlab("score " + sweep + " --out " + dir.path("gated") + " --expect " + source_path("scenarios/quickstart.yaml"));
  EXPECT_EQ(gated.exit_code, 0) << gated.out;
  EXPECT_NE(gated.out.find("dead_reckoning: its thresholds held in 3 of 3 runs"), std::string::npos) << gated.out;
  // Scored alone, gaussian keeps its bounds; dead_reckoning's are left out, and said so.
  const CommandResult alone = run_driftlab("score " + sweep + " --topic /estimate/gaussian --out " + dir.path("alone") + " --expect " +
                                           source_path("scenarios/quickstart.yaml"));
  EXPECT_EQ(alone.exit_code, 0) << alone.out;
  EXPECT_NE(alone.out.find("note: expect.dead_reckoning of " + source_path("scenarios/quickstart.yaml") +
                           " left out: no estimate is scored as dead_reckoning"),
            std::string::npos) << alone.out;
  EXPECT_NE(alone.out.find("gaussian: its thresholds held in 3 of 3 runs"), std::string::npos) << alone.out;
  // The scores are a sweep folder: compare sets them beside the sweep's own.
  const CommandResult compared = run_driftlab("compare " + sweep + " " + dir.path("scored"));
  EXPECT_EQ(compared.exit_code, 0) << compared.out;
  EXPECT_NE(compared.out.find("gaussian"), std::string::npos) << compared.out;
}

TEST(ScoreSweep, RecordingsAreGatedByExpectSweepAndAMissingOneFails) {
  TempDir dir;
  const std::string sweep = swept_with_bags(dir);
  // An estimator's recordings: two bags, and a TUM file (with its covariance) from a run of the third seed.
  fs::create_directories(dir.path("recorded"));
  fs::copy_file(sweep + "/bags/seed1.bag", dir.path("recorded/seed1.bag"));
  fs::copy_file(sweep + "/bags/seed2.bag", dir.path("recorded/seed2.bag"));
  const CommandResult ran = run_driftlab("-q run " + source_path("scenarios/quickstart.yaml") + " --seed 3 --out " + dir.path("run3"));
  ASSERT_EQ(ran.exit_code, 0) << ran.out;
  fs::copy_file(dir.path("run3/gaussian.tum"), dir.path("recorded/seed3.tum"));
  fs::copy_file(dir.path("run3/gaussian.cov"), dir.path("recorded/seed3.cov"));
  const std::string score = "score " + sweep + " " + dir.path("recorded") + " --topic /estimate/gaussian --name gaussian --out " +
                            dir.path("scored") + " --junit " + dir.path("score.xml") + " --expect ";
  const std::string held = dir.write("held.yaml",
                                     "expect:\n  gaussian: {ape_translation_rmse_m: {max: 1.0}}\n"
                                     "expect_sweep:\n  gaussian:\n    success_rate: {min: 0.5}\n    nees_consistent: true\n");
  CommandResult r = run_driftlab(score + held);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("gaussian: its thresholds held in 3 of 3 runs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASSED gaussian.nees_consistent"), std::string::npos) << r.out;
  // Its 95th percentile of ATE is some centimetres: a bound of a millimetre is missed, exit 1, a JUnit failure.
  const std::string missed = dir.write("missed.yaml", "expect_sweep:\n  gaussian:\n    ate_rmse_m: {p95: {max: 0.001}}\n");
  r = run_driftlab(score + missed);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAILED gaussian.ate_rmse_m.p95"), std::string::npos) << r.out;
  EXPECT_NE(testing::read_file(dir.path("score.xml")).find("<failure message=\"FAILED gaussian.ate_rmse_m.p95"), std::string::npos);
  // Every run's expect: bounds gate when there is no expect_sweep.
  const std::string strict = dir.write("strict.yaml", "expect:\n  gaussian: {ape_translation_rmse_m: {max: 0.001}}\n");
  r = run_driftlab(score + strict);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAILED 3 of 3 runs missed an expect: bound"), std::string::npos) << r.out;
  // A run the estimator left no recording of fails the score, by name.
  fs::remove(dir.path("recorded/seed3.tum"));
  r = run_driftlab(score + held);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("holds no recording of run seed3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED 1 run(s) ended in an error"), std::string::npos) << r.out;
  // Two recordings of one run: which was meant? Bad input.
  fs::copy_file(dir.path("recorded/seed2.bag"), dir.path("recorded/seed2.db3"));
  r = run_driftlab(score + held);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("for the one run seed2: keep one recording a run"), std::string::npos) << r.out;
}

// --bag-format mcap: the bags are ROS 2 MCAP files, and the sweep scores from them as from ROS 1 bags.
TEST(ScoreSweep, ASweepOfMcapBagsScoresAsItsRos1Twin) {
  TempDir dir;
  const std::string sweep = "-q sweep " + source_path("scenarios/quickstart.yaml") + " --seeds 1..2 -j 2 --set duration_s=20 --bag";
  ASSERT_EQ(run_driftlab(sweep + " --out " + dir.path("ros1")).exit_code, 0);
  ASSERT_EQ(run_driftlab(sweep + " --bag-format mcap --out " + dir.path("ros2")).exit_code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir.path("ros2/bags/seed2.mcap")));
  ASSERT_EQ(run_driftlab("score " + dir.path("ros1") + " --out " + dir.path("s1")).exit_code, 0);
  ASSERT_EQ(run_driftlab("score " + dir.path("ros2") + " --out " + dir.path("s2")).exit_code, 0);
  EXPECT_EQ(testing::read_file(dir.path("s1/sweep.csv")), testing::read_file(dir.path("s2/sweep.csv")));
  const CommandResult alone = run_driftlab(sweep.substr(0, sweep.size() - 6) + " --bag-format mcap --out " + dir.path("no"));
  EXPECT_EQ(alone.exit_code, 2) << alone.out;
  EXPECT_NE(alone.out.find("--bag-format mcap names the format of --bag's bags: give --bag too"), std::string::npos) << alone.out;
}

// Shards of a sweep with bags merge into one folder with every bag, which scores as the unsharded sweep's.
TEST(ScoreSweep, AMergeOfShardsKeepsTheirBags) {
  TempDir dir;
  const std::string sweep = "-q sweep " + source_path("scenarios/quickstart.yaml") + " --seeds 1..3 -j 1 --bag --set duration_s=20";
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = dir.path(std::string("shard") + shard[0]);
    const CommandResult r = run_driftlab(sweep + " --shard " + shard + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  EXPECT_TRUE(fs::is_regular_file(dir.path("shard1/bags/seed1.bag")));
  EXPECT_TRUE(fs::is_regular_file(dir.path("shard2/bags/seed2.bag")));
  const CommandResult merged = run_driftlab("-q merge " + dir.path("shard1") + " " + dir.path("shard2") + " --out " + dir.path("merged"));
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  for (const char* bag : {"seed1.bag", "seed2.bag", "seed3.bag"}) EXPECT_TRUE(fs::is_regular_file(dir.path("merged/bags/") + bag)) << bag;
  const CommandResult scored = run_driftlab("score " + dir.path("merged") + " --out " + dir.path("scored"));
  EXPECT_EQ(scored.exit_code, 0) << scored.out;
  EXPECT_NE(scored.out.find("3 runs: 3 passed every threshold"), std::string::npos) << scored.out;
}

}  // namespace
}  // namespace driftlab
