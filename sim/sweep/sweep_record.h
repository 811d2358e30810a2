// SPDX-License-Identifier: Apache-2.0
// One run of a sweep as a row of sweep.csv: the run's identity, outcome, hash
// and every estimator's metrics, written at full precision (%.17g, so that
// a row read back gives the same doubles) and read back by `driftlab merge`.
//
// Columns: run, combination, one per grid axis (its key), seed, status,
// passed, thresholds_missed, trajectory_hash, sim_time_s, then per estimator
// <name>.thresholds_missed and <name>.<metric> for every metric of
// TrajectoryMetrics::names(); an empty cell is NaN. status is "ok", "tipped"
// (the chassis tipped over and the run stopped) or "error: <message>".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/session/expectations.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/sweep/sweep_plan.h"

namespace driftlab {

struct EstimatorRecord {
  std::string name;
  int thresholds_missed = 0;    // of this estimator's `expect:` bounds
  std::vector<double> metrics;  // in TrajectoryMetrics::names() order
};

struct RunRecord {
  SweepRun run;
  std::string status = "ok";
  bool passed = false;        // ok, and every `expect:` bound held
  int thresholds_missed = 0;  // goals' included
  std::uint64_t trajectory_hash = 0;
  double sim_time_s = 0.0;
  std::vector<EstimatorRecord> estimators;  // in the scenario's order; empty for errors
  double wall_time_s = 0.0;  // measured in the worker; never written to sweep.csv

  bool ok() const { return status == "ok"; }
};

RunRecord make_run_record(const SweepRun& run, const RunResult& result, const std::vector<ExpectationOutcome>& outcomes);
// A run that produced no result (an exception, a worker that died).
RunRecord error_record(const SweepRun& run, const std::string& message);

// The metric columns a sweep folder's sweep.csv may hold: TrajectoryMetrics::names(),
// or those before degenerate_covariance_samples was one (whose value is then NaN).
std::vector<std::string> metrics_before_degenerate_count();

// The header line (no newline) for a sweep of these grid keys and estimators.
std::string sweep_csv_header(const SweepPlan& plan, const std::vector<std::string>& estimator_names,
                             const std::vector<std::string>& metrics = TrajectoryMetrics::names());
// One row (no newline); the grid columns come from the plan.
std::string sweep_csv_row(const SweepPlan& plan, const RunRecord& record);
// Parses one row written by sweep_csv_row under `header`; throws ConfigError
// positioned at `file`:`line` naming the column when a cell does not parse or
// the row does not belong to the plan.
// `metrics`: the header's metric columns, of TrajectoryMetrics::names() in its
// order; the record's metrics are all of names(), NaN for those not there.
RunRecord parse_sweep_csv_row(const SweepPlan& plan, const std::vector<std::string>& estimator_names,
                              const std::string& row, const std::string& file, int line,
                              const std::vector<std::string>& metrics = TrajectoryMetrics::names());

// RFC 4180 cells: quoted when they hold a comma, a quote or a line break.
std::string csv_cell(const std::string& text);
std::vector<std::string> split_csv_row(const std::string& row);

}  // namespace driftlab
