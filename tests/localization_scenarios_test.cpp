// SPDX-License-Identifier: Apache-2.0
// Localization's claims over seeds (the thresholds the scenarios claim): office_global finds
// the robot in at least 18 of 20 seeds, kidnapped recovers in as many (both
// through `driftlab sweep --check`, the scenarios' own expect_sweep gates),
// and the kidnapping itself is a world event the run reports.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/estimator_types/mcl_type.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/sweep/sweep_record.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::CommandResult;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// Sweeps seeds 1..20 of a scenario on two worker processes with its own
// expect_sweep gate (--check), and counts the seeds whose `mcl` converged.
int converged_of_20(const std::string& scenario_name, double* worst_time_s) {
  TempDir dir;
  const CommandResult sweep = run_driftlab("sweep " + source_path("scenarios/" + scenario_name + ".yaml") +
                                           " --seeds 1..20 -j 2 --check --out " + dir.path("sweep"));
  EXPECT_EQ(sweep.exit_code, 0) << sweep.out;
  const std::string csv = read_file(dir.path("sweep/sweep.csv"));
  std::vector<std::vector<std::string>> rows;
  for (std::size_t start = 0; start < csv.size();) {
    const std::size_t end = csv.find('\n', start);
    rows.push_back(split_csv_row(csv.substr(start, end - start)));
    start = end + 1;
  }
  const auto column = [&](const std::string& name) {
    const auto& header = rows.at(0);
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t seed = column("seed"), converged_at = column("mcl.converged"),
                    time = column("mcl.convergence_time_s"), ate = column("mcl.ate_after_convergence_m");
  EXPECT_EQ(rows.size(), 21u);
  int converged = 0;
  *worst_time_s = 0.0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    std::printf("[ figure ] %s seed %2s: converged %s at %5.1f s, ATE after %.4f m\n", scenario_name.c_str(),
                row.at(seed).c_str(), row.at(converged_at).c_str(), std::atof(row.at(time).c_str()),
                std::atof(row.at(ate).c_str()));
    if (row.at(converged_at) == "1") {
      ++converged;
      *worst_time_s = std::max(*worst_time_s, std::atof(row.at(time).c_str()));
    }
  }
  return converged;
}

TEST(OfficeGlobal, FindsTheRobotInAtLeast18Of20Seeds) {
  double worst_s = 0.0;
  EXPECT_GE(converged_of_20("office_global", &worst_s), 18);
  std::printf("[ figure ] office_global: slowest convergence %.1f s\n", worst_s);
}

// The same claim on the office known only as an occupancy grid (a
// map_server map): walls extruded from its cells, free space from its free ones.
TEST(OfficeMapGlobal, FindsTheRobotOnTheGridInAtLeast18Of20Seeds) {
  double worst_s = 0.0;
  EXPECT_GE(converged_of_20("office_map_global", &worst_s), 18);
  std::printf("[ figure ] office_map_global: slowest convergence %.1f s\n", worst_s);
}

// The laser's three scenarios hold their own sweep gates (driftlab sweep --check).
TEST(LaserScenarios, HoldTheirSweepGates) {
  for (const char* name : {"office_global_laser", "corridor_tracking_laser", "kidnapped_laser"}) {
    TempDir dir;
    const CommandResult sweep = run_driftlab("sweep " + source_path(std::string("scenarios/") + name + ".yaml") +
                                             " -j 2 --check --out " + dir.path("sweep"));
    EXPECT_EQ(sweep.exit_code, 0) << name << ": " << sweep.out;
  }
}

// The laser's consistency test under a right belief: corridor_tracking_laser's
// field filter with the test armed (its defaults) over seeds 1-5, 7 minutes
// of tracking along a corridor that looks alike all along, raises no alarm;
// kidnapped_laser's alarms after the carry and confirms it before the robot
// stops, and the filter ends where the robot is.
TEST(LaserScenarios, TheConsistencyTestStaysQuietWhileTrackingAndConfirmsTheCarry) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Scenario scenario = load_scenario(source_path("scenarios/corridor_tracking_laser.yaml"));
    scenario.seed = seed;
    for (EstimatorConfig& estimator : scenario.estimators) {
      auto* mcl = estimator.settings_as<MclTypeSettings>();
      if (estimator.name != "mcl" || mcl == nullptr) continue;
      mcl->mcl.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
      mcl->mcl.recovery_test.readings_per_second = 0.0;  // the scanner's rate, as the scenario key's default
    }
    const RunResult result = run_scenario(scenario);
    for (const RunEvent& event : result.events) {
      EXPECT_EQ(event.what.find("recovery"), std::string::npos) << "seed " << seed << " at " << event.t_s << ": " << event.what;
    }
  }
  const RunResult kidnapped = run_scenario(load_scenario(source_path("scenarios/kidnapped_laser.yaml")));
  std::vector<RunEvent> tests;
  for (const RunEvent& event : kidnapped.events) {
    if (event.source == "mcl") tests.push_back(event);
  }
  ASSERT_EQ(tests.size(), 2u);
  EXPECT_GT(tests[0].t_s, 15.0);
  EXPECT_NE(tests[0].what.find("recovery test: readings inconsistent with the samples"), std::string::npos) << tests[0].what;
  EXPECT_LT(tests[1].t_s, 30.0);  // the robot stops moving at about 31 s
  EXPECT_NE(tests[1].what.find("recovery: confirmed by fresh readings"), std::string::npos) << tests[1].what;
  const EstimateResult& mcl = kidnapped.estimates.at(1);
  ASSERT_EQ(mcl.name, "mcl");
  EXPECT_LT(mcl.metrics.final_position_error_m, 0.3);
}

TEST(OfficeGlobalKld, ConvergesAsOftenAsTheFixedCountOnAFractionOfItsSamples) {
  // The KLD-adaptive filter holds office_global's claim (18 of 20 seeds,
  // through its own expect_sweep gate), and over seeds 1-5 of both it
  // carries under a fifth of the fixed count's 10,000 samples on average,
  // with an accuracy after convergence within 2 cm of the fixed count's.
  double worst_s = 0.0;
  EXPECT_GE(converged_of_20("office_global_kld", &worst_s), 18);
  double fixed_ate = 0.0, kld_ate = 0.0, kld_samples = 0.0, records = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const char* name : {"office_global", "office_global_kld"}) {
      Scenario scenario = load_scenario(source_path(std::string("scenarios/") + name + ".yaml"));
      scenario.seed = seed;
      const RunResult result = run_scenario(scenario);
      const EstimateResult& mcl = result.estimates.at(1);
      ASSERT_EQ(mcl.name, "mcl");
      const bool kld = std::string(name) == "office_global_kld";
      (kld ? kld_ate : fixed_ate) += mcl.metrics.ate_after_convergence_m / 5.0;
      if (!kld) continue;
      for (const std::size_t count : mcl.sample_counts) kld_samples += static_cast<double>(count), records += 1.0;
    }
  }
  std::printf("[ figure ] office_global_kld: %.0f samples on average over seeds 1-5 (fixed: 10000); ATE after convergence %.4f m (fixed %.4f m)\n",
              kld_samples / records, kld_ate, fixed_ate);
  EXPECT_LT(kld_samples / records, 2000.0);
  EXPECT_LT(kld_ate, fixed_ate + 0.02);
}

TEST(CorridorTracking, HoldsItsSweepGate) {
  TempDir dir;
  const CommandResult sweep = run_driftlab("sweep " + source_path("scenarios/corridor_tracking.yaml") +
                                           " --seeds 1..20 -j 2 --check --out " + dir.path("sweep"));
  EXPECT_EQ(sweep.exit_code, 0) << sweep.out;
}

TEST(Kidnapped, RecoversInAtLeast18Of20Seeds) {
  double worst_s = 0.0;
  EXPECT_GE(converged_of_20("kidnapped", &worst_s), 18);
  std::printf("[ figure ] kidnapped: slowest re-convergence %.1f s after the start (kidnapped at 15 s)\n", worst_s);
}

TEST(Kidnapped, TheRunReportsTheKidnappingAndTheRecovery) {
  const RunResult result = run_scenario(load_scenario(source_path("scenarios/kidnapped.yaml")));
  ASSERT_GE(result.events.size(), 2u);
  EXPECT_EQ(result.events[0].source, "world");
  EXPECT_DOUBLE_EQ(result.events[0].t_s, 15.0);
  EXPECT_NE(result.events[0].what.find("kidnapped"), std::string::npos);
  EXPECT_EQ(result.events[1].source, "mcl");
  EXPECT_GT(result.events[1].t_s, 15.0);
  EXPECT_LT(result.events[1].t_s, 18.0);  // noticed within three turns of the ring
  EXPECT_NE(result.events[1].what.find("recovery"), std::string::npos);
  // Truth jumps by the kidnapping; dead reckoning's wheels saw nothing.
  const Trajectory& truth = result.truth;
  EXPECT_NEAR(truth.back().pose.x_m, 2.0, 0.1);
  EXPECT_NEAR(truth.back().pose.y_m, -2.5, 0.1);
}

}  // namespace
}  // namespace driftlab
