// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_record.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace driftlab {

namespace {

constexpr int kFixedColumnsBeforeGrid = 2;  // run, combination
constexpr int kFixedColumnsAfterGrid = 6;   // seed ... sim_time_s

std::string number_cell(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";  // a worst-case score, kept as one
  if (!std::isfinite(value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> split_csv_row(const std::string& row) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (quoted) {
      if (c == '"' && i + 1 < row.size() && row[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

RunRecord make_run_record(const SweepRun& run, const RunResult& result, const std::vector<ExpectationOutcome>& outcomes) {
  RunRecord r;
  r.run = run;
  r.status = result.robot_tipped ? "tipped" : "ok";
  if (result.non_finite_records > 0) {  // scores of NaN estimates are no scores: an error, not a result
    r.status = "error: " + std::to_string(result.non_finite_records) + " of " + std::to_string(result.records) +
               " records had a NaN or infinite estimate";
  }
  r.trajectory_hash = result.trajectory_hash;
  r.sim_time_s = result.sim_time_s;
  r.wall_time_s = result.wall_time_s;
  for (const EstimateResult& estimate : result.estimates) {
    EstimatorRecord e;
    e.name = estimate.name;
    for (const auto& named : estimate.metrics.named_values()) e.metrics.push_back(named.second);
    for (const auto& outcome : outcomes) e.thresholds_missed += outcome.expectation.estimator == e.name && !outcome.passed;
    r.estimators.push_back(e);
  }
  for (const auto& outcome : outcomes) r.thresholds_missed += !outcome.passed;
  r.passed = r.ok() && r.thresholds_missed == 0;
  return r;
}

RunRecord error_record(const SweepRun& run, const std::string& message) {
  RunRecord r;
  r.run = run;
  r.status = "error: " + message;
  for (char& c : r.status) {
    if (c == '\n' || c == '\r') c = ' ';  // one row, one line
  }
  return r;
}

std::vector<std::string> metrics_before_degenerate_count() {
  std::vector<std::string> metrics;
  for (const std::string& name : TrajectoryMetrics::names()) {
    if (name != "degenerate_covariance_samples") metrics.push_back(name);
  }
  return metrics;
}

std::string sweep_csv_header(const SweepPlan& plan, const std::vector<std::string>& estimator_names,
                             const std::vector<std::string>& metrics) {
  std::string header = "run,combination";
  for (const GridAxis& axis : plan.grid) header += "," + csv_cell(axis.key);
  header += ",seed,status,passed,thresholds_missed,trajectory_hash,sim_time_s";
  for (const std::string& name : estimator_names) {
    header += "," + name + ".thresholds_missed";
    for (const std::string& metric : metrics) header += "," + name + "." + metric;
  }
  return header;
}

std::string sweep_csv_row(const SweepPlan& plan, const RunRecord& r) {
  std::string row = std::to_string(r.run.index) + "," + std::to_string(r.run.combination);
  for (const ScenarioOverride& value : plan.grid_values(r.run.combination)) row += "," + csv_cell(value.value);
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, r.trajectory_hash);
  row += "," + std::to_string(r.run.seed) + "," + csv_cell(r.status) + "," + (r.passed ? "1" : "0") + "," +
         std::to_string(r.thresholds_missed) + "," + (r.ok() || r.status == "tipped" ? hash : "") + "," +
         (r.estimators.empty() ? "" : number_cell(r.sim_time_s));
  for (const EstimatorRecord& e : r.estimators) {
    row += "," + std::to_string(e.thresholds_missed);
    for (const double value : e.metrics) row += "," + number_cell(value);
  }
  return row;
}

RunRecord parse_sweep_csv_row(const SweepPlan& plan, const std::vector<std::string>& estimator_names,
                              const std::string& row, const std::string& file, int line,
                              const std::vector<std::string>& metrics) {
  const std::vector<std::string> cells = split_csv_row(row);
  const std::size_t grid = plan.grid.size();
  const std::size_t per_estimator = 1 + metrics.size();
  const std::size_t fixed = kFixedColumnsBeforeGrid + grid + kFixedColumnsAfterGrid;
  const auto fail = [&](std::size_t column, const std::string& message) {
    throw ConfigError({file, line, static_cast<int>(column + 1)}, message);
  };
  if (cells.size() != fixed && cells.size() != fixed + per_estimator * estimator_names.size()) {
    fail(0, "expected " + std::to_string(fixed + per_estimator * estimator_names.size()) + " cells (or " +
                std::to_string(fixed) + " for a run without results), got " + std::to_string(cells.size()));
  }
  const auto whole = [&](std::size_t column, const char* what) {
    char* end = nullptr;
    const std::string& cell = cells[column];
    const unsigned long long value = std::strtoull(cell.c_str(), &end, 10);
    if (cell.empty() || *end != '\0' || cell[0] == '-') fail(column, std::string(what) + " must be a whole number, got '" + cell + "'");
    return static_cast<std::uint64_t>(value);
  };
  const auto number = [&](std::size_t column) {
    const std::string& cell = cells[column];
    if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
    char* end = nullptr;
    const double value = std::strtod(cell.c_str(), &end);
    if (*end != '\0') fail(column, "expected a number, got '" + cell + "'");
    return value;
  };
  RunRecord r;
  const std::size_t index = whole(0, "run");
  if (index >= plan.run_count()) fail(0, "run " + std::to_string(index) + " is not in this sweep's plan");
  r.run = plan.run(index);
  if (whole(1, "combination") != r.run.combination) fail(1, "does not match the plan's combination of this run");
  const std::vector<ScenarioOverride> values = plan.grid_values(r.run.combination);
  for (std::size_t i = 0; i < grid; ++i) {
    if (cells[2 + i] != values[i].value) fail(2 + i, "does not match the plan's value of " + values[i].key);
  }
  std::size_t c = 2 + grid;
  if (whole(c, "seed") != r.run.seed) fail(c, "does not match the plan's seed of this run");
  r.status = cells[++c];
  if (r.status != "ok" && r.status != "tipped" && r.status.rfind("error: ", 0) != 0) fail(c, "unknown status '" + r.status + "'");
  r.passed = whole(++c, "passed") != 0;
  r.thresholds_missed = static_cast<int>(whole(++c, "thresholds_missed"));
  ++c;
  if (!cells[c].empty()) {
    char* end = nullptr;
    r.trajectory_hash = std::strtoull(cells[c].c_str(), &end, 16);
    if (*end != '\0' || cells[c].size() != 16) fail(c, "trajectory_hash must be 16 hex digits");
  }
  r.sim_time_s = number(++c);
  ++c;
  if (cells.size() == fixed) return r;
  for (const std::string& name : estimator_names) {
    EstimatorRecord e;
    e.name = name;
    e.thresholds_missed = static_cast<int>(whole(c++, "thresholds_missed"));
    std::size_t next = 0;  // of `metrics`
    for (const std::string& name : TrajectoryMetrics::names()) {
      const bool present = next < metrics.size() && metrics[next] == name;
      e.metrics.push_back(present ? number(c++) : std::numeric_limits<double>::quiet_NaN());
      next += present;
    }
    r.estimators.push_back(e);
  }
  return r;
}

}  // namespace driftlab
