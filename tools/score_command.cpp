// SPDX-License-Identifier: Apache-2.0
#include "tools/score_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/logs/log_text.h"
#include "tools/command_output.h"
#include "tools/output_file.h"
#include "tools/read_progress_line.h"
#include "tools/score_bounds.h"
#include "tools/score_junit.h"
#include "tools/score_sweep.h"

namespace driftlab {

namespace {

JsonValue statistics_json(const ErrorStatistics& s) {
  return {{"count", s.count},      {"rmse", json_number(s.rmse)}, {"mean", json_number(s.mean)},
          {"median", json_number(s.median)}, {"std", json_number(s.std)}, {"min", json_number(s.min)},
          {"max", json_number(s.max)}, {"sse", json_number(s.sse)}};
}

void print_statistics(const char* what, const ErrorStatistics& s) {
  std::printf("  %-22s rmse %.6g  mean %.6g  median %.6g  std %.6g  min %.6g  max %.6g  (%zu)\n", what, s.rmse, s.mean,
              s.median, s.std, s.min, s.max, s.count);
}

void print_score(const TrajectoryScore& s, const ScoreSettings& settings, const TrajectoryFile& estimate, bool localizes) {
  std::printf("%s (%s): %zu of %zu poses matched", s.name.c_str(), estimate.path.c_str(), s.matched, s.matched + s.unmatched);
  if (!estimate.stamped) {
    std::printf(" pose by pose (no stamps)");
  } else if (settings.interpolate) {
    std::printf(" (the truth interpolated at its stamps)");
  } else {
    std::printf(" (stamps within %g s)", settings.max_difference_s);
  }
  if (s.offset_estimate) {
    const TimeOffsetEstimate& o = *s.offset_estimate;
    std::printf("\n  time offset estimated: %+.6f s [%+.6f, %+.6f] (95%%, t over %zu stretches of %zu poses); relative error RMS %.4g there",
                o.offset_s, o.low_s, o.high_s, kOffsetStretches, o.poses, o.rms_relative_error);
  } else if (s.offset_s != 0.0) {
    std::printf("\n  time offset given: %+.6f s", s.offset_s);
  }
  std::printf("\n  alignment: scale %.9g, rotation %.9g rad, translation (%.9g, %.9g) m\n", s.alignment.scale,
              s.alignment.rotation_rad, s.alignment.translation_m.x(), s.alignment.translation_m.y());
  print_statistics("APE translation m", s.ape_translation_m);
  print_statistics("APE rotation rad", s.ape_rotation_rad);
  print_statistics("RPE translation m", s.rpe_translation_m);
  print_statistics("RPE rotation rad", s.rpe_rotation_rad);
  const TrajectoryMetrics& m = s.metrics;
  std::printf("  driftlab: ATE %.4f m, RPE %.4f m/m, final %.4f m %.4f rad, max %.4f m", m.ate_rmse_m, m.rpe_trans_m_per_m,
              m.final_position_error_m, m.final_heading_error_rad, m.max_position_error_m);
  if (!std::isnan(m.nees_mean)) std::printf(", NEES %.2f, in95 %.0f%%", m.nees_mean, 100.0 * m.in_95_ellipse_fraction);
  if (m.degenerate_covariance_samples > 0) {
    std::printf(", %.0f sample(s) with a degenerate covariance (NEES inf)", m.degenerate_covariance_samples);
  }
  std::printf("\n");
  if (!s.covariance_note.empty()) std::printf("  %s\n", s.covariance_note.c_str());
  if (localizes && m.converged == 0.0) {
    std::printf("  never settled within 0.3 m and 10 deg for the rest of the trajectory\n");
  } else if (localizes) {
    std::printf("  converged at %.3f s (within 0.3 m and 10 deg from then on); ATE after that %.4f m\n", m.convergence_time_s,
                m.ate_after_convergence_m);
  }
  if (s.tilted > 0) {
    std::printf("  warning: %zu poses tilt more than %.2f rad in roll or pitch; scored by their yaw in the plane\n", s.tilted,
                kMostTilt_rad);
  }
}

// The truth and the estimates the options name: files, a run folder's, a bag's topics.
void load_trajectories(const ScoreCommandOptions& options, TrajectoryFile* truth, std::vector<TrajectoryFile>* estimates) {
  std::error_code error;
  if (is_bag_path(options.truth)) {
    *truth = read_truth_bag(options, options.truth);
    if (options.estimates.empty()) *estimates = read_estimates(options, options.truth);
  } else if (std::filesystem::is_directory(options.truth, error)) {
    RunFolderTrajectories folder = read_run_folder_trajectories(options.truth);
    *truth = std::move(folder.truth);
    if (options.estimates.empty()) *estimates = std::move(folder.estimates);
  } else {
    *truth = read_estimates(options, options.truth).front();
    truth->name = "truth";
  }
  for (const std::string& path : options.estimates) {
    for (TrajectoryFile& e : read_estimates(options, path)) estimates->push_back(std::move(e));
  }
  if (estimates->empty()) throw ConfigError({options.truth, 0, 0}, "no estimate to score: name one or more trajectory files after the truth");
}

JsonValue score_json(const TrajectoryScore& s, const TrajectoryFile& estimate) {
  JsonValue metrics = JsonValue::object();
  for (const auto& [name, value] : score_values(s)) metrics[name] = json_number(value);
  return {{"name", s.name},
          {"file", estimate.path},
          {"matched", s.matched},
          {"unmatched", s.unmatched},
          {"offset_s", json_number(s.offset_s)},
          {"offset_estimated",
           s.offset_estimate ? JsonValue{{"offset_s", json_number(s.offset_estimate->offset_s)},
                                         {"interval_95_s", {json_number(s.offset_estimate->low_s), json_number(s.offset_estimate->high_s)}},
                                         {"poses", s.offset_estimate->poses},
                                         {"rms_relative_error", json_number(s.offset_estimate->rms_relative_error)}}
                             : JsonValue()},
          {"alignment",
           {{"scale", json_number(s.alignment.scale)},
            {"rotation_rad", json_number(s.alignment.rotation_rad)},
            {"translation_m", {json_number(s.alignment.translation_m.x()), json_number(s.alignment.translation_m.y())}}}},
          {"ape_translation_m", statistics_json(s.ape_translation_m)},
          {"ape_rotation_rad", statistics_json(s.ape_rotation_rad)},
          {"rpe_translation_m", statistics_json(s.rpe_translation_m)},
          {"rpe_rotation_rad", statistics_json(s.rpe_rotation_rad)},
          {"metrics", metrics},
          {"covariance_note", s.covariance_note.empty() ? JsonValue() : JsonValue(s.covariance_note)},
          {"tilted_poses", s.tilted}};
}

}  // namespace

FileScores score_files(const ScoreCommandOptions& options, bool report) {
  const ScoreSettings settings = score_settings(options);
  if (!options.junit_file.empty()) check_output_file(options.junit_file, kJunitSignature);
  TrajectoryFile truth;
  std::vector<TrajectoryFile> estimates;
  load_trajectories(options, &truth, &estimates);
  std::vector<std::string> names;
  std::vector<ScoredEstimate> scored;
  for (const TrajectoryFile& e : estimates) {
    if (std::find(names.begin(), names.end(), e.name) != names.end()) {
      throw ConfigError({e.path, 0, 0}, "is scored as '" + e.name + "', as an estimate before it: give the files names of their own");
    }
    names.push_back(e.name);
    scored.push_back({e.name, !e.covariances.empty(), options.localizes});
  }
  const ScoreBounds bounds = options.expect_file.empty() ? ScoreBounds{} : read_score_bounds(options.expect_file, scored, false);
  if (report) {
    for (const std::string& note : bounds.notes) std::printf("note: %s\n", note.c_str());
    std::printf("driftlab score: truth %s (%zu poses, %s to %s s)\n", truth.path.c_str(), truth.poses.size(),
                shortest_text(truth.poses.front().t_s).c_str(), shortest_text(truth.poses.back().t_s).c_str());
  }
  FileScores out;
  out.scores = JsonValue::array();
  out.verdicts = JsonValue::array();
  std::vector<TrajectoryScore> results;
  for (const TrajectoryFile& estimate : estimates) {
    results.push_back(score_trajectory(truth, estimate, settings));
    if (report) print_score(results.back(), settings, estimate, options.localizes);
    out.scores.push_back(score_json(results.back(), estimate));
  }
  const std::vector<ScoreBoundOutcome> outcomes = judge_score_bounds(bounds.per_run, names, results);
  std::size_t missed = 0;
  for (const ScoreBoundOutcome& o : outcomes) {
    missed += !o.held;
    if (report) std::printf("%s\n", o.describe().c_str());
    out.verdicts.push_back({{"estimate", o.bound.estimate}, {"metric", o.bound.metric}, {"value", json_number(o.value)},
                            {"min", o.bound.min ? json_number(*o.bound.min) : JsonValue()},
                            {"max", o.bound.max ? json_number(*o.bound.max) : JsonValue()}, {"passed", o.held}});
  }
  if (report && !outcomes.empty()) std::printf("bounds: %zu of %zu held\n", outcomes.size() - missed, outcomes.size());
  if (!options.junit_file.empty()) write_output_file(options.junit_file, score_junit(truth.path, results, outcomes), kJunitSignature);
  out.passed = missed == 0;
  return out;
}

int score_command(const ScoreCommandOptions& options) {
  ReadProgressLine progress(stderr);
  const ReadProgressListening listening(progress.listener());
  if (is_sweep_with_bags(options.truth)) return score_sweep_command(options);
  if (!options.out_dir.empty()) throw std::invalid_argument("score: --out writes a scored sweep's folder: the truth must be a sweep folder");
  const FileScores scores = score_files(options, true);
  note_output_value("scores", scores.scores);
  note_output_value("expectations", scores.verdicts);
  note_output_value("passed", scores.passed);
  return scores.passed ? 0 : 1;
}

}  // namespace driftlab
