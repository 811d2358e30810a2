// SPDX-License-Identifier: Apache-2.0
#include "tools/log_commands.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "estimators/umbmark.h"
#include "sim/config/config_error.h"
#include "sim/logs/log_replay.h"
#include "sim/logs/log_text.h"
#include "sim/logs/odometry_fit.h"
#include "sim/logs/square_stops.h"
#include "sim/render/run_snapshot.h"
#include "sim/session/estimation_session.h"
#include "sim/session/run_folder.h"
#include "sim/run/run_cost.h"
#include "sim/run/umbmark_runner.h"
#include "tools/invocation.h"
#include "tools/output_file.h"
#include "tools/read_progress_line.h"
#include "tools/run_report.h"

namespace driftlab {

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitMissed = 1;
constexpr int kExitBadInput = 2;

// --validate: kfold, kfold:K, first-half or none; false for anything else.
bool read_validation(const std::string& text, OdometryFitSettings* settings) {
  if (text == "none" || text == "first-half") {
    settings->validation = text == "none" ? FitValidation::kNone : FitValidation::kFirstHalf;
    return true;
  }
  int folds = 5;
  if (text.rfind("kfold:", 0) == 0) {
    const std::string k = text.substr(6);
    if (k.empty() || k.size() > 2 || k.find_first_not_of("0123456789") != std::string::npos) return false;
    folds = std::stoi(k);
  } else if (text != "kfold") {
    return false;
  }
  if (folds < kFewestFolds || folds > kMostFolds) return false;
  settings->validation = FitValidation::kKFold;
  settings->folds = folds;
  return true;
}

}  // namespace

int fit_command(const std::string& config_path, const FitCommand& command,
                const std::function<int(const std::vector<std::string>&)>& plot) {
  ReadProgressLine progress(stderr);
  const ReadProgressListening listening(progress.listener());
  const ReplayConfig config = load_replay_config(config_path);
  if (!command.out_file.empty()) check_output_file(command.out_file, kFitBlockSignature);
  if (!command.plot_file.empty()) {
    if (std::filesystem::path(command.plot_file).extension() != ".png") {
      std::fprintf(stderr, "driftlab fit: --plot %s: must be a .png file\n", command.plot_file.c_str());
      return kExitBadInput;
    }
    check_output_file(command.plot_file, kPngSignature);
  }
  OdometryFitSettings settings;
  settings.window_s = command.window_s;
  settings.systematic = command.systematic;
  settings.robust = command.robust;
  if (command.time_offset == "auto") {
    settings.time_offset_auto = true;
  } else if (!command.time_offset.empty()) {
    char* end = nullptr;
    const double offset = std::strtod(command.time_offset.c_str(), &end);
    if (end == command.time_offset.c_str() || *end != '\0' || !(std::abs(offset) <= kMostLogStamp_s)) {
      std::fprintf(stderr, "driftlab fit: --time-offset must be auto or seconds within ±1e10, got '%s'\n",
                   command.time_offset.c_str());
      return kExitBadInput;
    }
    settings.time_offset_s = offset;
  }
  if (!read_validation(command.validate, &settings)) {
    std::fprintf(stderr, "driftlab fit: --validate must be kfold, kfold:K (K from 2 to 20), first-half or none, got '%s'\n",
                 command.validate.c_str());
    return kExitBadInput;
  }
  OdometryFitReport report;
  try {
    report = fit_odometry_log(config, settings);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "driftlab fit: %s: %s\n", config_path.c_str(), e.what());
    return kExitBadInput;
  }
  std::printf("%s\n%s", report.report(config_path).c_str(), report.yaml_block(config_path).c_str());
  if (!command.out_file.empty()) write_output_file(command.out_file, report.yaml_block(config_path), kFitBlockSignature);
  if (!command.plot_file.empty()) {
    // The residuals go to the script through a file beside the plot, removed after.
    const std::string csv = command.plot_file + ".residuals-" + std::to_string(::getpid()) + ".csv";
    {
      std::ofstream out(csv, std::ios::binary);
      out << fit_residuals_csv(config, settings, report);
      if (!out) throw std::runtime_error("cannot write " + csv);
    }
    const int code = plot({"--fit-residuals", csv, "--out", command.plot_file});
    std::error_code error;
    std::filesystem::remove(csv, error);
    if (code != kExitPassed) return code;
  }
  // A model that fails on data it did not see is a missed check, as a missed threshold is.
  const bool failed = report.held_out.scheme != FitValidation::kNone && report.held_out.pooled.checked && !report.held_out.holds;
  return failed ? kExitMissed : kExitPassed;
}

int umbmark_command(const std::string& scenario_path, const std::string& stops_file, double side_m, int runs,
                    double wheelbase_m) {
  if (!stops_file.empty()) {
    if (!(wheelbase_m > 0.0)) {
      std::fprintf(stderr, "driftlab umbmark: --from needs --wheelbase (the odometry's, m)\n");
      return kExitBadInput;
    }
    const auto stops = read_square_stops(stops_file);
    try {
      std::printf("driftlab umbmark: %zu logged stops, %.3f m squares, wheelbase %.4f m\n%s", stops.size(), side_m,
                  wheelbase_m, umbmark(stops, side_m, wheelbase_m).report().c_str());
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s: %s\n", stops_file.c_str(), e.what());
      return kExitBadInput;
    }
    return kExitPassed;
  }
  if (scenario_path.empty()) {
    std::fprintf(stderr, "driftlab umbmark: give a scenario, or --from a file of stops\n");
    return kExitBadInput;
  }
  const Scenario scenario = load_scenario(scenario_path);
  UmbmarkSettings settings;
  settings.side_m = side_m;
  settings.runs = runs;
  const UmbmarkOutcome outcome = run_umbmark(scenario, settings);
  std::printf("driftlab umbmark: %s, %.1f m squares, %d runs each way (seeds %llu to %llu)\n", scenario.name.c_str(), side_m,
              runs, static_cast<unsigned long long>(scenario.seed), static_cast<unsigned long long>(scenario.seed + runs - 1));
  for (const auto* session : {&outcome.before, &outcome.after}) {
    std::printf("%s\n", session == &outcome.before ? "\nthe robot as built:" : "\nwith that odometry_calibration:");
    for (const auto& stop : session->stops) {
      std::printf("  %-3s stop (%+.4f, %+.4f) m\n", stop.clockwise ? "cw" : "ccw", stop.x_m, stop.y_m);
    }
    std::printf("%s", session->result.report().c_str());
  }
  std::printf("\nE_max,syst %.4f m before, %.4f m after: %.1f times smaller\n", outcome.before.result.e_max_systematic_m,
              outcome.after.result.e_max_systematic_m, outcome.improvement);
  return kExitPassed;
}

int replay_command(const std::string& config_path, std::string out_dir, bool allow_large) {
  ReadProgressLine progress(stderr);
  const ReadProgressListening listening(progress.listener());
  const ReplayConfig config = load_replay_config(config_path);
  const double memory_bytes = replay_log_memory_bytes(config);
  if (!allow_large && memory_bytes > CostLimits{}.memory_bytes) {
    std::fprintf(stderr, "driftlab replay: %s: would hold about %.1f GB of memory for its logs (%.0f MB of text and the "
                         "messages of the topics it reads); the limit is %.1f GB; give --allow-large to replay it anyway\n",
                 config_path.c_str(), memory_bytes / 1e9, replay_log_bytes(config) / 1e6, CostLimits{}.memory_bytes / 1e9);
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = "runs/" + config.setup.name + "-replay";
  // Refuses a folder that is not driftlab's before the replay starts; the
  // records stream into it, so a long log's estimates are not all kept.
  RunFolderWriter folder(out_dir);
  OffscreenSnapshots snapshots;
  RecordOptions recording;
  recording.snapshots = &snapshots;
  recording.folder = &folder;
  recording.keep_last = kTrailRecords;
  RunResult result;
  try {
    result = replay_log(config, recording);
  } catch (const EstimatorFailure& failure) {
    keep_failed_run(failure, out_dir, config.setup);
  }
  const auto outcomes = check_expectations(config.setup.expectations, result);
  folder.finish(config.setup, result, outcomes, {{"invocation.json", invocation_json({})}});
  std::printf("driftlab replay: %s: %.1f s of log (%zu estimates recorded%s) in %.2f s, hash %016llx\n",
              config.setup.name.c_str(), result.sim_time_s, result.records,
              !config.has_truth() ? ", no ground truth: nothing scored" : ", scored against the truth",
              result.wall_time_s, static_cast<unsigned long long>(result.trajectory_hash));
  return report_run(result, outcomes, out_dir);
}

}  // namespace driftlab
