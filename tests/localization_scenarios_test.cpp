// Localization's claims over seeds (issue thresholds): office_global finds
// the robot in at least 18 of 20 seeds, kidnapped recovers in as many, and
// the kidnapping itself is a world event the run reports.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;

const EstimateResult& estimate_named(const RunResult& result, const std::string& name) {
  for (const EstimateResult& estimate : result.estimates) {
    if (estimate.name == name) return estimate;
  }
  throw std::runtime_error("no estimator " + name);
}

// Runs seeds 1..20 of a scenario and counts those whose `mcl` converged.
int converged_of_20(const std::string& scenario_name, double* worst_time_s) {
  int converged = 0;
  *worst_time_s = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const RunResult result = run_scenario(load_scenario(source_path("scenarios/" + scenario_name + ".yaml"), seed));
    const TrajectoryMetrics& m = estimate_named(result, "mcl").metrics;
    std::printf("[ figure ] %s seed %2d: converged %d at %5.1f s, ATE after %.4f m, %zu events, %.0fx real time\n",
                scenario_name.c_str(), static_cast<int>(seed), static_cast<int>(m.converged), m.convergence_time_s,
                m.ate_after_convergence_m, result.events.size(), result.real_time_factor());
    if (m.converged == 1.0) {
      ++converged;
      *worst_time_s = std::max(*worst_time_s, m.convergence_time_s);
    }
  }
  return converged;
}

TEST(OfficeGlobal, FindsTheRobotInAtLeast18Of20Seeds) {
  double worst_s = 0.0;
  EXPECT_GE(converged_of_20("office_global", &worst_s), 18);
  std::printf("[ figure ] office_global: slowest convergence %.1f s\n", worst_s);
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
