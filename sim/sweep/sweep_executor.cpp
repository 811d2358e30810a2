// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_executor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>

#include "sim/session/expectations.h"
#include "sim/run/scenario_runner.h"
#include "sim/sweep/sweep_worker_pool.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> estimator_names(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& e : scenario.estimators) names.push_back(e.name);
  return names;
}

fs::path record_path(const std::string& dir, std::size_t run) {
  return fs::path(dir) / (std::to_string(run) + ".csv");
}

// "# wall_time_s 0.25" then the row.
void write_record(const std::string& dir, const SweepPlan& plan, const RunRecord& record) {
  const fs::path path = record_path(dir, record.run.index);
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    char line[64];
    std::snprintf(line, sizeof line, "# wall_time_s %.6f\n", record.wall_time_s);
    out << line << sweep_csv_row(plan, record) << "\n";
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write file");
  }
  fs::rename(temporary, path);
}

// The record of a finished run, or false when there is none (yet).
bool read_record(const std::string& dir, const SweepPlan& plan, const std::vector<std::string>& names,
                 std::size_t run, RunRecord* record) {
  const fs::path path = record_path(dir, run);
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string first, row;
  if (!std::getline(in, first) || !std::getline(in, row)) return false;
  double wall = 0.0;
  if (std::sscanf(first.c_str(), "# wall_time_s %lf", &wall) != 1) return false;
  *record = parse_sweep_csv_row(plan, names, row, path.string(), 2);
  record->wall_time_s = wall;
  return record->run.index == run;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// This shard's runs without a record in the folder (an --resume finds the
// others there); the records found go into `finished`, counted in `progress`.
// A run that ended in an error is made again: the cause may have been the machine.
std::vector<std::size_t> runs_to_make(const SweepPlan& plan, const std::string& records_dir,
                                      const std::vector<std::string>& names, std::map<std::size_t, RunRecord>* finished,
                                      SweepProgress* progress) {
  std::vector<std::size_t> pending;
  for (std::size_t run = 0; run < plan.run_count(); ++run) {
    if (!plan.in_shard(run)) continue;
    ++progress->total;
    RunRecord record;
    if (read_record(records_dir, plan, names, run, &record) && record.status.rfind("error", 0) != 0) {
      progress->missed += !record.passed;
      finished->emplace(run, record);
    } else {
      pending.push_back(run);
    }
  }
  return pending;
}

// The runs in flight and how far their simulated time has come, read from the workers' slots.
void count_in_flight(const SweepWorkerPool& pool, const SweepPlan& plan, const std::vector<Scenario>& combinations,
                     SweepProgress* progress) {
  progress->in_flight = pool.size();
  progress->in_flight_share = 0.0;
  for (std::size_t i = 0; i < pool.size(); ++i) {
    const double duration_s = combinations[plan.run(pool.run_of(i)).combination].duration_s;
    progress->in_flight_share += std::clamp(pool.sim_time_s(i) / duration_s, 0.0, 1.0);
  }
}

// Why a worker that gave no record ended, from its wait status and the
// estimator call it had in flight (a plugin's, which can end its process).
std::string worker_death(int status, const std::string& in_flight) {
  const std::string where = in_flight.empty() ? "" : " in " + in_flight;
  return WIFSIGNALED(status) ? std::string("the worker died of signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                   strsignal(WTERMSIG(status)) + ")" + where
                             : "the worker exited with status " + std::to_string(WEXITSTATUS(status)) + where + " and no record";
}

// Kills each worker whose estimator call has run past its limit, noting why by its run.
void stop_overrun_calls(SweepWorkerPool* pool, std::map<std::size_t, std::string>* stopped) {
  for (std::size_t i = 0; i < pool->size(); ++i) {
    const EstimatorCallWatch& watch = pool->watch(i);
    if (stopped->count(pool->run_of(i)) || !call_overran(watch, monotonic_seconds())) continue;
    char limit[64];
    std::snprintf(limit, sizeof limit, " did not return within its timeout_s (%g s)", watch.limit_s.load());
    (*stopped)[pool->run_of(i)] = call_in_flight(watch) + limit;
    pool->stop(i);  // its closed pipe shows in a later wait
  }
}

}  // namespace

RunRecord run_sweep_run(const SweepRun& run, Scenario scenario, std::atomic<double>* sim_time_s,
                        const SweepResultKeeper& keep_result) {
  const auto start = std::chrono::steady_clock::now();
  scenario.seed = run.seed;
  scenario.snapshots.clear();  // a sweep scores; `driftlab run --seed` shows
  // The sweep spreads its runs over the cores; a filter's own threads would
  // only contend with them (and change nothing in the results).
  for (EstimatorConfig& estimator : scenario.estimators) {
    if (estimator.type->use_one_thread) estimator.type->use_one_thread(&estimator);
  }
  RunRecord record;
  try {
    RunOptions options;
    options.recording.keep_last = 1;  // a row needs the scores, not the trajectories
    if (keep_result) {
      options.recording.keep_last = std::numeric_limits<std::size_t>::max();  // a bag needs them all
      options.keep_encoder_readings = true;
    }
    options.progress_sim_time_s = sim_time_s;
    const RunResult result = run_scenario(scenario, options);
    if (keep_result) keep_result(run, scenario, result);
    record = make_run_record(run, result, check_expectations(scenario.expectations, result));
  } catch (const std::bad_alloc&) {
    record = error_record(run, "out of memory");
  } catch (const std::exception& e) {
    record = error_record(run, e.what());
  }
  record.wall_time_s = seconds_since(start);
  return record;
}

SweepExecution execute_sweep(const SweepPlan& plan, const std::vector<Scenario>& combinations,
                             const SweepExecutionOptions& options) {
  if (combinations.size() != plan.combination_count() || combinations.empty()) {
    throw std::invalid_argument("execute_sweep: one scenario per combination is needed");
  }
  if (options.workers < 1) throw std::invalid_argument("execute_sweep: workers must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> names = estimator_names(combinations.front());
  SweepExecution execution;
  SweepProgress progress;
  std::map<std::size_t, RunRecord> finished;
  const std::vector<std::size_t> pending = runs_to_make(plan, options.records_dir, names, &finished, &progress);
  execution.resumed = progress.resumed = progress.done = finished.size();
  if (options.on_progress) options.on_progress(progress);

  SweepWorkerPool pool(static_cast<std::size_t>(options.workers), options.fork_hooks);  // gives everything back on every path out
  const SweepWorkerPool::Work work = [&](std::size_t run, std::atomic<double>* sim_time_s) {
    const SweepRun sweep_run = plan.run(run);
    const Scenario& scenario = combinations[sweep_run.combination];
    write_record(options.records_dir, plan,
                 options.run_one ? options.run_one(sweep_run, scenario, sim_time_s)
                                 : run_sweep_run(sweep_run, scenario, sim_time_s, options.keep_result));
  };
  std::size_t next = 0;
  const auto assign = [&](std::size_t index) { pool.assign(index, pending[next++]); };
  const auto report = [&]() {
    progress.elapsed_s = seconds_since(start);
    count_in_flight(pool, plan, combinations, &progress);
    if (options.on_progress) options.on_progress(progress);
  };
  const auto finish_run = [&](std::size_t run, RunRecord record) {
    (record.status.rfind("error", 0) == 0 ? progress.errors : progress.missed) += !record.passed;
    ++progress.done;
    execution.runs_wall_time_s += record.wall_time_s;
    finished.emplace(run, std::move(record));
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(options.workers), pending.size());
  for (std::size_t i = 0; i < workers; ++i) pool.start(work);
  for (std::size_t i = 0; i < pool.size(); ++i) assign(i);
  const int interval_ms = std::max(1, static_cast<int>(std::lround(1000.0 * options.progress_interval_s)));
  auto last_report = std::chrono::steady_clock::now();
  std::map<std::size_t, std::string> stopped;  // run → the call that ran past its limit
  while (pool.size() > 0) {
    const std::vector<std::size_t> ready = pool.wait(std::min(interval_ms, 500));
    stop_overrun_calls(&pool, &stopped);
    if (seconds_since(last_report) >= options.progress_interval_s) {
      report();  // runs in flight: the bar moves between finished runs too
      last_report = std::chrono::steady_clock::now();
    }
    if (ready.empty()) continue;
    for (const std::size_t i : ready) {  // highest first: retiring one keeps the others' indices
      const std::size_t run = pool.run_of(i);
      RunRecord record;
      if (pool.answered(i) && read_record(options.records_dir, plan, names, run, &record)) {
        finish_run(run, std::move(record));
        if (next < pending.size()) {
          assign(i);
        } else {
          pool.retire(i);  // EOF on its pipe: the worker exits
        }
      } else {
        // The worker died (or broke its protocol, or ran past a call's limit) during its run.
        const std::string in_flight = call_in_flight(pool.watch(i));
        const int status = pool.retire(i);
        record = error_record(plan.run(run), stopped.count(run) ? stopped[run] : worker_death(status, in_flight));
        write_record(options.records_dir, plan, record);
        finish_run(run, std::move(record));
        if (next < pending.size()) {
          pool.start(work);
          assign(pool.size() - 1);
        }
      }
      report();
      last_report = std::chrono::steady_clock::now();
    }
  }
  for (auto& [run, record] : finished) execution.records.push_back(std::move(record));
  execution.wall_time_s = seconds_since(start);
  return execution;
}

}  // namespace driftlab
