#include "sim/sweep_executor.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include "sim/expectations.h"
#include "sim/scenario_runner.h"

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

}  // namespace

RunRecord run_sweep_run(const SweepRun& run, Scenario scenario) {
  const auto start = std::chrono::steady_clock::now();
  scenario.seed = run.seed;
  scenario.snapshots.clear();  // a sweep scores; `driftlab run --seed` shows
  RunRecord record;
  try {
    const RunResult result = run_scenario(scenario);
    record = make_run_record(run, result, check_expectations(scenario.expectations, result));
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
  std::vector<std::size_t> pending;
  for (std::size_t run = 0; run < plan.run_count(); ++run) {
    if (!plan.in_shard(run)) continue;
    ++progress.total;
    RunRecord record;
    // A run that ended in an error is run again: the cause may have been the machine.
    if (read_record(options.records_dir, plan, names, run, &record) && record.status.rfind("error", 0) != 0) {
      progress.failed += !record.passed;
      finished.emplace(run, record);
    } else {
      pending.push_back(run);
    }
  }
  execution.resumed = progress.resumed = progress.done = finished.size();
  if (options.on_progress && progress.done > 0) options.on_progress(progress);

  std::map<pid_t, std::size_t> active;
  std::size_t next = 0;
  while (next < pending.size() || !active.empty()) {
    while (next < pending.size() && active.size() < static_cast<std::size_t>(options.workers)) {
      const SweepRun run = plan.run(pending[next]);
      std::fflush(nullptr);  // the child must not write the parent's buffered output again
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
      if (pid == 0) {
        int status = 0;
        try {
          write_record(options.records_dir, plan, run_sweep_run(run, combinations[run.combination]));
        } catch (...) {
          status = 3;
        }
        std::fflush(nullptr);
        ::_exit(status);
      }
      active.emplace(pid, pending[next]);
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for a worker process: ") + std::strerror(errno));
    }
    const auto it = active.find(pid);
    if (it == active.end()) continue;  // not one of ours
    const std::size_t run = it->second;
    active.erase(it);
    RunRecord record;
    if (!read_record(options.records_dir, plan, names, run, &record)) {
      std::string why = WIFSIGNALED(status) ? std::string("the worker died of signal ") + std::to_string(WTERMSIG(status)) +
                                                   " (" + strsignal(WTERMSIG(status)) + ")"
                                             : "the worker exited with status " + std::to_string(WEXITSTATUS(status)) +
                                                   " and no record";
      record = error_record(plan.run(run), why);
      write_record(options.records_dir, plan, record);
    }
    progress.failed += !record.passed;
    ++progress.done;
    execution.runs_wall_time_s += record.wall_time_s;
    progress.elapsed_s = seconds_since(start);
    finished.emplace(run, record);
    if (options.on_progress) options.on_progress(progress);
  }
  for (auto& [run, record] : finished) {
    execution.records.push_back(std::move(record));
  }
  execution.wall_time_s = seconds_since(start);
  return execution;
}

}  // namespace driftlab
