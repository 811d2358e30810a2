// SPDX-License-Identifier: Apache-2.0
// A sweep folder: sweep.json (the plan, every combination's statistics and
// the expect_sweep outcomes) and sweep.csv (one row a run, see sweep_record.h).
// Nothing in either depends on wall time or on how the runs were spread over
// workers, shards or machines: the same plan gives the same bytes, and
// `driftlab merge` of a sweep's shards writes exactly what the unsharded sweep
// writes. While running, the folder is DIR.partial, which also holds the
// workers' records (records/<run>.csv) and the plan (plan.json, so --resume can
// check that it continues the same sweep); it is renamed to DIR when complete.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/run/scenario.h"
#include "sim/sweep/sweep_aggregate.h"
#include "sim/sweep/sweep_expectations.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"

namespace driftlab {

std::string sweep_plan_json(const SweepPlan& plan);

// A sweep written with --bag keeps each run as bags/<name>.bag, the name
// "seed<N>", or "combination<K>-seed<N>" (K from 1) with a grid; the same
// name is what `driftlab score` looks for among the estimates recorded from it.
inline constexpr char kSweepBagsFolder[] = "bags";
std::string sweep_bag_name(const SweepPlan& plan, const SweepRun& run);
// The bag's file in bags/: the name and the plan's ending (.bag, or .mcap with --bag-format mcap).
std::string sweep_bag_file(const SweepPlan& plan, const SweepRun& run);
std::string sweep_json(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                       const std::vector<CombinationAggregate>& combinations,
                       const std::vector<SweepExpectationOutcome>& outcomes);
std::string sweep_csv(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records);
// JUnit XML: a suite of runs (a testcase a run; errors and tipped robots are
// errors, missed per-run thresholds are listed in the testcase's output, not
// failures, since the sweep's gate is expect_sweep) and a suite of the
// expect_sweep outcomes (a failed bound is a failure).
std::string sweep_junit(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                        const std::vector<SweepExpectationOutcome>& outcomes);

// DIR.partial
std::string sweep_staging_dir(const std::string& dir);
// How a sweep meets the DIR.partial of an interrupted one: a fresh start
// refuses one that holds finished runs (they are not thrown away unasked),
// --resume continues it (the same plan), --restart discards it.
enum class SweepStart { kFresh, kResume, kRestart };
// Creates DIR.partial/records (with plan.json) and returns the records folder.
// Throws std::runtime_error, one line, for a DIR.partial that `start` may not
// use, or an existing DIR that is not a sweep folder driftlab wrote whole.
std::string prepare_sweep_staging(const std::string& dir, const SweepPlan& plan, SweepStart start);
// Writes the files into DIR.partial (created when absent), drops the records,
// and renames it to DIR, replacing an earlier sweep folder there (one that
// holds only what driftlab wrote: owned_folder.h).
void finish_sweep_folder(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

struct SweepFolderContents {
  SweepPlan plan;
  std::vector<std::string> estimator_names;
  std::vector<RunRecord> records;  // in run order
};
// Reads a sweep folder's plan (sweep.json) and rows (sweep.csv); throws
// ConfigError naming the file, line and column of anything malformed.
SweepFolderContents read_sweep_folder(const std::string& dir);

}  // namespace driftlab
