// SPDX-License-Identifier: Apache-2.0
#include "tools/sweep_bench.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include <unistd.h>

#include "estimators/sample_summary.h"
#include "sim/run/scenario.h"
#include "sim/sweep/sweep_aggregate.h"
#include "sim/sweep/sweep_executor.h"
#include "sim/sweep/sweep_expectations.h"
#include "sim/sweep/sweep_folder.h"

namespace driftlab {

namespace {

struct SweepTiming {
  double wall_s = 0.0;  // the whole sweep
  double runs_s = 0.0;  // the runs' own time, summed
};

SweepTiming time_sweep(const SweepPlan& plan, const Scenario& scenario, int workers, const std::string& dir) {
  const auto start = std::chrono::steady_clock::now();
  SweepExecutionOptions options;
  options.workers = workers;
  options.records_dir = prepare_sweep_staging(dir, plan, SweepStart::kRestart);
  const SweepExecution execution = execute_sweep(plan, {scenario}, options);
  const auto combinations = aggregate_sweep(plan, scenario, execution.records);
  const auto outcomes = check_sweep_expectations(scenario.sweep_expectations, combinations);
  finish_sweep_folder(dir, {{"sweep.json", sweep_json(plan, scenario, execution.records, combinations, outcomes)},
                            {"sweep.csv", sweep_csv(plan, scenario, execution.records)}});
  SweepTiming t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.runs_s = execution.runs_wall_time_s;
  return t;
}

}  // namespace

int run_sweep_bench(const std::string& scenario_path, int runs, int repeats) {
  SweepPlan plan;
  plan.set_scenario(scenario_path);
  for (int seed = 1; seed <= runs; ++seed) plan.seeds.push_back(static_cast<std::uint64_t>(seed));
  const Scenario scenario = load_scenario(plan.scenario_file);
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("driftlab-sweep-bench-" + std::to_string(::getpid()))).string();
  std::printf("sweep bench: %d runs of %s (%.0f s simulated each), median of %d, on %u cores\n", runs,
              scenario_path.c_str(), scenario.duration_s, repeats, std::thread::hardware_concurrency());
  std::vector<double> wall1, wall2, overhead;
  for (int r = 0; r < repeats; ++r) {
    // Alternating, so that a drift of the machine's speed reaches both alike.
    const SweepTiming one = time_sweep(plan, scenario, 1, dir);
    const SweepTiming two = time_sweep(plan, scenario, 2, dir);
    wall1.push_back(one.wall_s);
    wall2.push_back(two.wall_s);
    overhead.push_back((one.wall_s - one.runs_s) / one.runs_s);
    std::printf("  repeat %d: 1 worker %.2f s (runs' own %.2f s), 2 workers %.2f s (runs' own %.2f s)\n", r + 1, one.wall_s,
                one.runs_s, two.wall_s, two.runs_s);
  }
  std::filesystem::remove_all(dir);
  const double t1 = summarize(wall1).median, t2 = summarize(wall2).median;
  std::printf("1 worker:  %.2f s, %.2f runs/s\n", t1, runs / t1);
  std::printf("2 workers: %.2f s, %.2f runs/s: %.2fx the throughput of 1\n", t2, runs / t2, t1 / t2);
  std::printf("sweep overhead on 1 worker (forking, waiting, aggregation, writing): %.2f%% of the runs' own time\n",
              100.0 * summarize(overhead).median);
  return 0;
}

}  // namespace driftlab
