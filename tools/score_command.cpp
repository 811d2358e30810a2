// SPDX-License-Identifier: Apache-2.0
#include "tools/score_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/config/model_parameters.h"
#include "sim/config/nearest_name.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/log_text.h"
#include "tools/command_output.h"

namespace driftlab {

namespace {

struct Bound {
  std::string estimate, metric;
  std::optional<double> min, max;
  SourcePosition where;
};

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const auto& [name, value] : score_values(TrajectoryScore{})) names.push_back(name);
  return names;
}

// `expect: {NAME: {METRIC: {min: a, max: b}}}`, NAME one of the scored estimates.
std::vector<Bound> read_bounds(const std::string& path, const std::vector<std::string>& estimates) {
  const YAML::Node yaml = load_yaml_file(path);
  YamlMap root(yaml, path, "");
  std::vector<Bound> bounds;
  YamlMap expect = root.map("expect");
  const std::vector<std::string> metrics = metric_names();
  for (const std::string& name : expect.keys()) {
    if (std::find(estimates.begin(), estimates.end(), name) == estimates.end()) {
      const std::string near = nearest_name(name, estimates);
      expect.fail(name, "is not one of the estimates scored" + (near.empty() ? std::string() : "; did you mean " + near + "?"));
    }
    YamlMap of = expect.map(name);
    for (const std::string& metric : of.keys()) {
      if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
        const std::string near = nearest_name(metric, metrics);
        of.fail(metric, "is not a metric of a score (" + (near.empty() ? std::string() : "did you mean " + near + "? ") +
                            "docs/reference.md lists them)");
      }
      YamlMap range = of.map(metric);
      Bound b;
      b.estimate = name, b.metric = metric, b.where = position_of(range.node(), path);
      read_min_max(range, kAnyNumber, "a bound", &b.min, &b.max);
      range.finish();
      bounds.push_back(b);
    }
  }
  root.finish();
  return bounds;
}

// The command line has checked the names (CLI::IsMember).
TrajectoryFileFormat file_format(const std::string& name) {
  if (name == "tum") return TrajectoryFileFormat::kTum;
  if (name == "kitti") return TrajectoryFileFormat::kKitti;
  if (name == "csv") return TrajectoryFileFormat::kCsv;
  return TrajectoryFileFormat::kAuto;
}

TrajectoryAlignment alignment_of(const std::string& name) {
  if (name == "origin") return TrajectoryAlignment::kOrigin;
  if (name == "se2") return TrajectoryAlignment::kSe2;
  if (name == "sim2") return TrajectoryAlignment::kSim2;
  return TrajectoryAlignment::kNone;
}

JsonValue statistics_json(const ErrorStatistics& s) {
  return {{"count", s.count},      {"rmse", json_number(s.rmse)}, {"mean", json_number(s.mean)},
          {"median", json_number(s.median)}, {"std", json_number(s.std)}, {"min", json_number(s.min)},
          {"max", json_number(s.max)}, {"sse", json_number(s.sse)}};
}

void print_statistics(const char* what, const ErrorStatistics& s) {
  std::printf("  %-22s rmse %.6g  mean %.6g  median %.6g  std %.6g  min %.6g  max %.6g  (%zu)\n", what, s.rmse, s.mean,
              s.median, s.std, s.min, s.max, s.count);
}

void print_score(const TrajectoryScore& s, const ScoreSettings& settings, const TrajectoryFile& estimate) {
  std::printf("%s (%s): %zu of %zu poses matched", s.name.c_str(), estimate.path.c_str(), s.matched, s.matched + s.unmatched);
  if (!estimate.stamped) {
    std::printf(" pose by pose (no stamps)");
  } else if (settings.interpolate) {
    std::printf(" (the truth interpolated at its stamps)");
  } else {
    std::printf(" (stamps within %g s)", settings.max_difference_s);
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
  if (std::isfinite(m.nees_mean)) std::printf(", NEES %.2f, in95 %.0f%%", m.nees_mean, 100.0 * m.in_95_ellipse_fraction);
  std::printf("\n");
  if (!s.covariance_note.empty()) std::printf("  %s\n", s.covariance_note.c_str());
  if (s.tilted > 0) {
    std::printf("  warning: %zu poses tilt more than %.2f rad in roll or pitch; scored by their yaw in the plane\n", s.tilted,
                kMostTilt_rad);
  }
}

// A driftlab bag's estimates: its /estimate/NAME topics.
std::vector<std::string> estimate_topics(const std::string& bag_path) {
  std::vector<std::string> topics;
  const std::unique_ptr<BagReader> bag = open_bag(bag_path);
  for (const BagTopic& topic : bag->topics()) {
    if (topic.name.rfind("/estimate/", 0) == 0) topics.push_back(topic.name);
  }
  return topics;
}

// The truth and the estimates the options name: files, a run folder's, a bag's topics.
void load_trajectories(const ScoreCommandOptions& options, TrajectoryFile* truth, std::vector<TrajectoryFile>* estimates) {
  const TrajectoryFileFormat format = file_format(options.format);
  // A bag's estimates: the topics named, else every /estimate/NAME topic.
  const auto bag_estimates = [&](const std::string& bag) {
    for (const std::string& topic : options.topics.empty() ? estimate_topics(bag) : options.topics) {
      estimates->push_back(read_bag_trajectory(bag, topic));
    }
  };
  std::error_code error;
  if (is_bag_path(options.truth)) {
    const std::size_t colon = options.truth_tf.find(':');
    if (!options.truth_tf.empty() && (colon == std::string::npos || colon == 0 || colon + 1 == options.truth_tf.size())) {
      throw std::invalid_argument("score: --truth-tf must be PARENT:CHILD, got '" + options.truth_tf + "'");
    }
    *truth = options.truth_tf.empty()
                 ? read_bag_trajectory(options.truth, options.truth_topic)
                 : read_bag_trajectory(options.truth, "", options.truth_tf.substr(0, colon), options.truth_tf.substr(colon + 1));
    truth->name = "truth";
    if (options.estimates.empty()) bag_estimates(options.truth);
  } else if (std::filesystem::is_directory(options.truth, error)) {
    RunFolderTrajectories folder = read_run_folder_trajectories(options.truth);
    *truth = std::move(folder.truth);
    if (options.estimates.empty()) *estimates = std::move(folder.estimates);
  } else {
    *truth = read_trajectory_file(options.truth, format);
  }
  for (const std::string& path : options.estimates) {
    if (is_bag_path(path)) {
      bag_estimates(path);
    } else {
      estimates->push_back(read_trajectory_file(path, format));
    }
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

// Each bound held or missed, printed; a NaN (no NEES without a covariance, say) never holds. The misses.
int judge_bounds(const std::vector<Bound>& bounds, const std::vector<std::string>& names,
                 const std::vector<TrajectoryScore>& results, JsonValue* verdicts) {
  int missed = 0;
  for (const Bound& b : bounds) {
    const TrajectoryScore& s = results[static_cast<std::size_t>(std::find(names.begin(), names.end(), b.estimate) - names.begin())];
    double value = std::nan("");
    for (const auto& [name, v] : score_values(s)) {
      if (name == b.metric) value = v;
    }
    const bool held = std::isfinite(value) && (!b.min || value >= *b.min) && (!b.max || value <= *b.max);
    missed += !held;
    const std::string range = b.min && b.max ? "in [" + shortest_text(*b.min) + ", " + shortest_text(*b.max) + "]"
                              : b.min        ? ">= " + shortest_text(*b.min)
                                             : "<= " + shortest_text(*b.max);
    std::printf("%s %s.%s = %.6g, expected %s (%s)\n", held ? "held:  " : "MISSED:", b.estimate.c_str(), b.metric.c_str(), value,
                range.c_str(), format_position(b.where).c_str());
    verdicts->push_back({{"estimate", b.estimate}, {"metric", b.metric}, {"value", json_number(value)},
                         {"min", b.min ? json_number(*b.min) : JsonValue()}, {"max", b.max ? json_number(*b.max) : JsonValue()},
                         {"passed", held}});
  }
  if (!bounds.empty()) std::printf("bounds: %zu of %zu held\n", bounds.size() - static_cast<std::size_t>(missed), bounds.size());
  return missed;
}

}  // namespace

int score_command(const ScoreCommandOptions& options) {
  ScoreSettings settings = options.settings;
  settings.alignment = alignment_of(options.align);
  settings.rpe_unit = options.delta_unit == "m" ? RpeDelta::kMetres : RpeDelta::kFrames;
  if (settings.rpe_unit == RpeDelta::kFrames && settings.rpe_delta != std::floor(settings.rpe_delta)) {
    throw std::invalid_argument("score: --delta in frames must be a whole number, got " + shortest_text(settings.rpe_delta));
  }
  TrajectoryFile truth;
  std::vector<TrajectoryFile> estimates;
  load_trajectories(options, &truth, &estimates);
  std::vector<std::string> names;
  for (const TrajectoryFile& e : estimates) {
    if (std::find(names.begin(), names.end(), e.name) != names.end()) {
      throw ConfigError({e.path, 0, 0}, "is scored as '" + e.name + "', as an estimate before it: give the files names of their own");
    }
    names.push_back(e.name);
  }
  const std::vector<Bound> bounds = options.expect_file.empty() ? std::vector<Bound>{} : read_bounds(options.expect_file, names);

  std::printf("driftlab score: truth %s (%zu poses, %s to %s s)\n", truth.path.c_str(), truth.poses.size(),
              shortest_text(truth.poses.front().t_s).c_str(), shortest_text(truth.poses.back().t_s).c_str());
  JsonValue scores = JsonValue::array(), verdicts = JsonValue::array();
  std::vector<TrajectoryScore> results;
  for (const TrajectoryFile& estimate : estimates) {
    results.push_back(score_trajectory(truth, estimate, settings));
    print_score(results.back(), settings, estimate);
    scores.push_back(score_json(results.back(), estimate));
  }
  const int missed = judge_bounds(bounds, names, results, &verdicts);
  note_output_value("scores", scores);
  note_output_value("expectations", verdicts);
  note_output_value("passed", missed == 0);
  return missed == 0 ? 0 : 1;
}

}  // namespace driftlab
