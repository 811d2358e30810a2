// SPDX-License-Identifier: Apache-2.0
#include "tools/score_sweep.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/config/json_text.h"
#include "sim/session/owned_folder.h"
#include "sim/sweep/sweep_folder.h"
#include "tools/output_file.h"
#include "tools/score_bounds.h"
#include "tools/sweep_commands.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

// Where a run's recorded estimate may lie, as the recording tools name their
// output: rosbag record -O NAME.bag, ros2 bag record -o NAME (a folder), or a
// trajectory file.
const char* const kRecordedEndings[] = {".bag", "", ".db3", ".mcap", ".tum", ".csv", ".kitti", ".txt"};

// The recorded estimate of run `name` in `folder`: none (the run's error), or
// one; two candidates are bad input (which was meant?).
std::optional<std::string> recorded_estimate(const std::string& folder, const std::string& name) {
  std::vector<std::string> found;
  std::error_code error;
  for (const char* ending : kRecordedEndings) {
    const fs::path path = fs::path(folder) / (name + ending);
    const bool there = *ending ? fs::is_regular_file(path, error) : is_bag_path(path.string());
    if (there) found.push_back(path.string());
  }
  if (found.size() > 1) {
    throw ConfigError({folder, 0, 0}, "holds " + found[0] + " and " + found[1] + " for the one run " + name +
                                          ": keep one recording a run");
  }
  if (found.empty()) return std::nullopt;
  return found.front();
}

struct ScoredRun {
  RunRecord record;
  std::vector<TrajectoryScore> scores;
};

// One run's estimates scored against its bag's truth, or the run's error.
ScoredRun score_run(const ScoreCommandOptions& options, const ScoreSettings& settings, const RunRecord& swept,
                    const std::string& bag_path, const std::string& recorded) {
  ScoredRun out;
  out.record = swept;
  out.record.estimators.clear();
  if (!swept.ok()) return out;  // no result in the sweep: no bag to score against
  const TrajectoryFile truth = read_truth_bag(options, bag_path);  // a broken sweep folder is bad input
  // As are two recordings of one run; none is the run's error.
  const std::optional<std::string> found =
      options.estimates.empty() ? std::optional<std::string>(bag_path) : recorded_estimate(options.estimates.front(), recorded);
  try {
    std::string estimate_path = bag_path;
    if (!options.estimates.empty()) {
      if (!found) {
        throw ConfigError({options.estimates.front(), 0, 0}, "holds no recording of run " + recorded + " (" + recorded +
                                                                 ".bag, a rosbag2 folder " + recorded + "/, " + recorded +
                                                                 ".db3, .mcap, .tum, .csv, .kitti or .txt)");
      }
      estimate_path = *found;
    }
    for (TrajectoryFile& estimate : read_estimates(options, estimate_path)) {
      // A file's stem names its run, not its estimator: every run's must score under one name.
      if (!is_bag_path(estimate_path) && options.name.empty()) estimate.name = "estimate";
      out.scores.push_back(score_trajectory(truth, estimate, settings));
    }
    if (out.scores.empty()) throw ConfigError({estimate_path, 0, 0}, "holds no estimate to score (give --topic)");
  } catch (const ConfigError& e) {
    out.scores.clear();
    out.record = error_record(swept.run, e.what());
    out.record.trajectory_hash = swept.trajectory_hash;
  }
  return out;
}

// A scored run's row: its estimates' metrics and their `expect:` bounds.
void fill_record(const std::vector<ScoreBound>& bounds, const std::vector<std::string>& names, ScoredRun* run) {
  std::vector<std::string> scored;
  for (const TrajectoryScore& s : run->scores) scored.push_back(s.name);
  if (scored != names) {
    std::string listed;
    for (const std::string& n : scored) listed += (listed.empty() ? "" : ", ") + n;
    const RunRecord swept = run->record;
    run->record = error_record(swept.run, "its estimates are " + listed + ", not those of the sweep's first scored run");
    run->record.trajectory_hash = swept.trajectory_hash;
    return;
  }
  const std::vector<ScoreBoundOutcome> outcomes = judge_score_bounds(bounds, names, run->scores);
  run->record.thresholds_missed = 0;
  for (const TrajectoryScore& s : run->scores) {
    EstimatorRecord e;
    e.name = s.name;
    for (const ScoreBoundOutcome& o : outcomes) e.thresholds_missed += o.bound.estimate == s.name && !o.held;
    for (const auto& [metric, value] : s.metrics.named_values()) e.metrics.push_back(value);
    run->record.thresholds_missed += e.thresholds_missed;
    run->record.estimators.push_back(e);
  }
  run->record.passed = run->record.thresholds_missed == 0;
}

}  // namespace

bool is_sweep_with_bags(const std::string& path) {
  std::error_code error;
  return fs::is_regular_file(fs::path(path) / "sweep.json", error) && fs::is_directory(fs::path(path) / kSweepBagsFolder, error);
}

int score_sweep_command(const ScoreCommandOptions& options) {
  const ScoreSettings settings = score_settings(options);
  if (options.estimates.size() > 1 || (options.estimates.size() == 1 && (is_bag_path(options.estimates.front()) ||
                                                                         !fs::is_directory(options.estimates.front())))) {
    throw std::invalid_argument("score: a sweep folder is scored against one folder of recordings (a file or bag a run), "
                                "or against its own bags' estimates");
  }
  const SweepFolderContents sweep = read_sweep_folder(options.truth);
  const JsonValue sweep_json = read_json_file((fs::path(options.truth) / "sweep.json").string());
  const std::string scenario_name = sweep_json.contains("scenario") && sweep_json["scenario"].is_string()
                                        ? sweep_json["scenario"].get<std::string>()
                                        : fs::path(options.truth).filename().string();
  std::string out_dir = options.out_dir.empty() ? "runs/" + fs::path(options.truth).lexically_normal().filename().string() + "-scored"
                                                : options.out_dir;
  for (const std::string& input : {options.truth, options.estimates.empty() ? options.truth : options.estimates.front()}) {
    if (same_or_inside(out_dir, input) || same_or_inside(input, out_dir)) {
      throw std::invalid_argument("score: --out " + out_dir + " would replace or lie inside " + input + "; give another --out");
    }
  }
  std::printf("driftlab score: sweep %s (%zu runs), estimates from %s\n", options.truth.c_str(), sweep.records.size(),
              options.estimates.empty() ? "its bags' /estimate topics" : options.estimates.front().c_str());
  const auto bag_of = [&](const RunRecord& r) {
    return (fs::path(options.truth) / kSweepBagsFolder / sweep_bag_file(sweep.plan, r.run)).string();
  };
  std::vector<ScoredRun> runs;
  for (const RunRecord& r : sweep.records) runs.push_back(score_run(options, settings, r, bag_of(r), sweep_bag_name(sweep.plan, r.run)));

  // The estimates are those of the first run scored; the bounds are read against them.
  std::vector<std::string> names;
  std::vector<ScoredEstimate> scored;
  for (const ScoredRun& run : runs) {
    if (run.scores.empty()) continue;
    for (const TrajectoryScore& s : run.scores) {
      names.push_back(s.name);
      scored.push_back({s.name, std::isfinite(s.metrics.nees_mean), options.localizes});
    }
    break;
  }
  // With no run scored there is nothing to bound: the runs' errors are the verdict.
  const ScoreBounds bounds =
      options.expect_file.empty() || names.empty() ? ScoreBounds{} : read_score_bounds(options.expect_file, scored, true);
  for (const std::string& note : bounds.notes) std::printf("note: %s\n", note.c_str());
  std::vector<RunRecord> records;
  std::size_t runs_missed = 0;
  for (ScoredRun& run : runs) {
    if (!run.scores.empty()) fill_record(bounds.per_run, names, &run);
    runs_missed += run.record.ok() && run.record.thresholds_missed > 0;
    records.push_back(run.record);
  }

  Scenario scenario;
  scenario.name = scenario_name + " scored";
  for (const ScoredEstimate& e : scored) {
    EstimatorConfig config;
    config.name = e.name;
    config.localizes = e.localizes;
    scenario.estimators.push_back(config);
  }
  for (const ScoreBound& b : bounds.per_run) scenario.expectations.push_back({b.estimate, b.metric, b.min, b.max, b.where});
  scenario.sweep_expectations = bounds.sweep;
  if (!options.junit_file.empty()) check_output_file(options.junit_file, kJunitSignature);
  const FolderLock lock(out_dir, "sweep folder");
  SweepPlan plan = sweep.plan;
  plan.bags = false;  // the scores' folder holds none
  const int code = finish_sweep(plan, scenario, records, out_dir, options.junit_file, !bounds.sweep.empty(), false);
  if (code == 0 && bounds.sweep.empty() && runs_missed > 0) {
    std::printf("FAILED %zu of %zu runs missed an expect: bound (no expect_sweep: every run must hold them)\n", runs_missed,
                records.size());
    return 1;
  }
  return code;
}

}  // namespace driftlab
