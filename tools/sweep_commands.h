// SPDX-License-Identifier: Apache-2.0
// driftlab sweep, merge and compare: the command-line side of sim/sweep_*.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/run/scenario.h"
#include "sim/sweep/sweep_executor.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"

namespace driftlab {

struct SweepCommandOptions {
  std::string scenario_file;
  std::string seeds;  // empty: expect_sweep.seeds, else 1..10; "auto" or "auto:CAP": sequential
  std::vector<std::string> sets;
  std::vector<std::string> grid;
  int workers = 0;    // 0: every core
  std::string shard;  // "K/N", empty for the whole sweep
  std::string out_dir;
  std::string junit_file;
  bool check = false;
  bool resume = false;
  bool restart = false;
  bool allow_large = false;  // run even when the cost estimate is over its limits
  bool bags = false;         // also write each run as a bag, OUT/bags/<seed>.bag (or .mcap)
  std::string bag_format = "bag";  // bag (ROS 1) or mcap (ROS 2)
  bool quiet = false;  // no table (the bench)
  std::string baseline;  // a sweep folder the new sweep is compared to, by the scenario's expect_compare (with --check)

  // For a caller in its own process (the Python module), each may be empty:
  // applied to every scenario loaded (the estimators it adds);
  std::function<void(Scenario*)> adjust_scenario;
  // in place of the progress bar (may throw, which ends the sweep: Ctrl-C);
  std::function<void(const SweepProgress&)> on_progress;
  ForkHooks fork_hooks;
  // and false: SIGINT and SIGTERM are left as they are (the command line's
  // handler prints how to resume and ends the process).
  bool handle_signals = true;
};

// Exit codes: 0 done (and with --check every expect_sweep bound held), 1 a
// run ended in an error or (with --check) a bound was missed, 2 bad input.
int sweep_command(const SweepCommandOptions& options);
int merge_command(const std::vector<std::string>& shard_dirs, std::string out_dir, const std::string& junit_file,
                  bool check);
// `driftlab compare A B`: the table; with `check`, B held to the margins of
// `expect_file`'s expect_compare (default: the scenario B was swept from),
// exit 1 when one is not passed or a run of B ended in an error; JUnit to
// `junit_file` when given (which implies the check).
struct CompareCommandOptions {
  std::string a, b;
  bool check = false;
  std::string expect_file;
  std::string junit_file;
  bool junit_beside_sweep = false;  // junit_file holds the sweep's report: the suite goes in beside its own
};
int compare_command(const CompareCommandOptions& options);

// Aggregates a sweep's records, writes its folder (and JUnit), prints its
// summary: the end of sweep, merge and a scored sweep; the exit code as sweep_command's.
// `confidence`: of the bounds' intervals (0.95; a sequential sweep's split over its looks).
int finish_sweep(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                 const std::string& out_dir, const std::string& junit_file, bool check, bool quiet,
                 double confidence = 0.95);

}  // namespace driftlab
