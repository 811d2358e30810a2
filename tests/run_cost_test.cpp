// SPDX-License-Identifier: Apache-2.0
// The cost estimate that stands between a setting and hours of work: an upper
// bound of the right order for what a run writes, and the refusal (exit 2, one
// line, nothing written) of a run or sweep over its limits without --allow-large.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/run/run_cost.h"
#include "sim/run/scenario.h"
#include "test_support.h"

namespace driftlab {
namespace {

namespace fs = std::filesystem;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

double folder_bytes(const std::string& dir) {
  double bytes = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) bytes += static_cast<double>(entry.file_size());
  }
  return bytes;
}

TEST(RunCost, BoundsWhatTheQuickstartWritesWithinAFactorOfFour) {
  TempDir dir;
  const std::string quickstart = source_path("scenarios/quickstart.yaml");
  for (const bool record : {false, true}) {
    const std::string out = dir.path(record ? "recorded" : "plain");
    const auto result = run_driftlab("run " + quickstart + " --out " + out + (record ? " --record" : ""));
    ASSERT_EQ(result.exit_code, 0) << result.out;
    const RunCost cost = estimate_run_cost(load_scenario(quickstart), record);
    const double written = folder_bytes(out);
    EXPECT_GE(cost.folder_bytes, written) << "record " << record;
    EXPECT_LE(cost.folder_bytes, 4.0 * written) << "record " << record;
    EXPECT_EQ(run_cost_excess(cost), "");
  }
}

TEST(RunCost, ARunOverItsLimitsIsRefusedWithItsEstimateAndWritesNothing) {
  TempDir dir;
  const std::string quickstart = source_path("scenarios/quickstart.yaml");
  const std::string out = dir.path("run");
  const auto week = run_driftlab("run " + quickstart + " --set duration_s=604800 --out " + out);
  EXPECT_EQ(week.exit_code, 2);
  EXPECT_EQ(week.out, "driftlab run: " + quickstart +
                          ": would simulate 7 days in 1.21e+08 physics steps (duration_s, physics.step_s); the limit is a "
                          "day, 2e+07 steps; give --allow-large to run it anyway\n");
  EXPECT_FALSE(fs::exists(out));

  // A day with a record every millisecond: 24 GB of trajectories.
  const auto dense = run_driftlab("run " + quickstart + " --set duration_s=86400 --set encoders.period_s=0.005 "
                                  "--set record.period_s=0.005 --out " + out);
  EXPECT_EQ(dense.exit_code, 2);
  EXPECT_NE(dense.out.find(": would write about 22.8 GB (4 estimators' records every 0.005 s (record.period_s) over 86400 s "
                           "(duration_s)); the limit is 4.0 GB; give --allow-large"),
            std::string::npos)
      << dense.out;
  EXPECT_FALSE(fs::exists(out));

  // --allow-large passes the estimate: the run goes on to its folder, which
  // here is the user's and refused, so nothing runs for a week.
  dir.write("run/notes.txt", "mine\n");
  const auto allowed = run_driftlab("run " + quickstart + " --set duration_s=604800 --allow-large --out " + out);
  EXPECT_EQ(allowed.exit_code, 2);
  EXPECT_EQ(allowed.out.find("would simulate"), std::string::npos) << allowed.out;
  EXPECT_NE(allowed.out.find(out), std::string::npos) << allowed.out;
}

TEST(RunCost, AFiltersMapTablesAndSampleSetsCountAsMemory) {
  TempDir dir;
  // A hall 900 m square: its free-space grid fits (8.1e7 cells), its cone table does not.
  const std::string world = dir.write("hall.yaml",
                                      "surfaces: {tile: {friction: 0.9}}\nfloor: {surface: tile}\nwalls:\n"
                                      "  - {from: [-450, -450], to: [450, -450]}\n  - {from: [450, -450], to: [450, 450]}\n"
                                      "  - {from: [450, 450], to: [-450, 450]}\n  - {from: [-450, 450], to: [-450, -450]}\n");
  const std::string scenario = dir.write(
      "hall_mcl.yaml", "name: hall\nworld: " + world + "\nrobot: " + source_path("robots/pioneer3dx.urdf") +
                           "\nduration_s: 10\ncommands: [{at: 0, move: 1}]\nsonar: {enabled: true}\nestimators:\n"
                           "  m: {type: mcl, count: 1000, error_model: {k_range_m2_per_m: 1e-4, k_turn_rad2_per_rad: 1e-4, "
                           "k_drift_rad2_per_m: 1e-4}}\n");
  const RunCost cost = estimate_run_cost(load_scenario(scenario), false);
  EXPECT_GT(cost.memory_bytes, 2e10);
  EXPECT_LT(cost.memory_bytes, 3e10);
  EXPECT_NE(run_cost_excess(cost).find("of memory (mostly estimators.m's map tables over the world at 0.1 m cells); the limit is 8.0 GB"),
            std::string::npos)
      << run_cost_excess(cost);

  const RunCost samples = estimate_run_cost(
      load_scenario(source_path("scenarios/quickstart.yaml"), {}, {{"estimators.samples.count", "10000000"}}), false);
  EXPECT_GE(samples.memory_bytes, 6.4e8);
  EXPECT_NE(samples.memory_driver.find("10000000 samples (estimators.samples.count)"), std::string::npos) << samples.memory_driver;
}

TEST(RunCost, ASweepIsBoundedInAllAndByItsWorkersTogether) {
  const RunCost run = estimate_run_cost(load_scenario(source_path("scenarios/quickstart.yaml")), false);
  EXPECT_EQ(sweep_cost_excess(run, 10000, 2), "");  // 16 days simulated in all
  EXPECT_EQ(sweep_cost_excess(run, 100000, 2),
            "would simulate 162 days in all (1e+05 runs of 140 s); the limit is 30 days");
  RunCost heavy = run;
  heavy.memory_bytes = 3e9;
  heavy.memory_driver = "a test's";
  EXPECT_EQ(sweep_cost_excess(heavy, 20, 2), "");
  EXPECT_EQ(sweep_cost_excess(heavy, 20, 4),
            "would hold about 12.0 GB of memory on 4 workers together (each mostly a test's); the limit is 8.0 GB (fewer workers: -j)");
  EXPECT_EQ(sweep_cost_excess(heavy, 2, 4), "");  // two runs occupy two workers

  const auto refused = run_driftlab("sweep " + source_path("scenarios/quickstart.yaml") + " --seeds 1..100000 --out /nonexistent/sweep");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find("would simulate 162 days in all (1e+05 runs of 140 s); the limit is 30 days; give --allow-large"),
            std::string::npos)
      << refused.out;
}

}  // namespace
}  // namespace driftlab
