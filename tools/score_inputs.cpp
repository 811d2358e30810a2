// SPDX-License-Identifier: Apache-2.0
#include "tools/score_inputs.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "sim/config/config_error.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/log_text.h"

namespace driftlab {

namespace {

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

// A driftlab bag's estimates: its /estimate/NAME topics.
std::vector<std::string> estimate_topics(const std::string& bag_path) {
  std::vector<std::string> topics;
  const std::unique_ptr<BagReader> bag = open_bag(bag_path);
  for (const BagTopic& topic : bag->topics()) {
    if (topic.name.rfind("/estimate/", 0) == 0) topics.push_back(topic.name);
  }
  return topics;
}

}  // namespace

ScoreSettings score_settings(const ScoreCommandOptions& options) {
  ScoreSettings settings = options.settings;
  settings.alignment = alignment_of(options.align);
  settings.rpe_unit = options.delta_unit == "m" ? RpeDelta::kMetres : RpeDelta::kFrames;
  if (settings.rpe_unit == RpeDelta::kFrames && settings.rpe_delta != std::floor(settings.rpe_delta)) {
    throw std::invalid_argument("score: --delta in frames must be a whole number, got " + shortest_text(settings.rpe_delta));
  }
  if (settings.offset_search_s > 0.0 && settings.offset_s != 0.0) {
    throw std::invalid_argument("score: --offset gives the offset and --estimate-offset estimates it: give one");
  }
  return settings;
}

TrajectoryFile read_truth_bag(const ScoreCommandOptions& options, const std::string& bag_path) {
  const std::size_t colon = options.truth_tf.find(':');
  if (!options.truth_tf.empty() && (colon == std::string::npos || colon == 0 || colon + 1 == options.truth_tf.size())) {
    throw std::invalid_argument("score: --truth-tf must be PARENT:CHILD, got '" + options.truth_tf + "'");
  }
  TrajectoryFile truth = options.truth_tf.empty()
                             ? read_bag_trajectory(bag_path, options.truth_topic)
                             : read_bag_trajectory(bag_path, "", options.truth_tf.substr(0, colon), options.truth_tf.substr(colon + 1));
  truth.name = "truth";
  return truth;
}

std::vector<TrajectoryFile> read_estimates(const ScoreCommandOptions& options, const std::string& path) {
  std::vector<TrajectoryFile> estimates;
  if (!is_bag_path(path)) {
    estimates.push_back(read_trajectory_file(path, file_format(options.format)));
  } else {
    for (const std::string& topic : options.topics.empty() ? estimate_topics(path) : options.topics) {
      estimates.push_back(read_bag_trajectory(path, topic));
    }
  }
  if (!options.name.empty()) {
    if (estimates.size() != 1) {
      throw ConfigError({path, 0, 0}, "holds " + std::to_string(estimates.size()) +
                                          " estimates to score, and --name names one: give --topic, or leave --name out");
    }
    estimates.front().name = options.name;
  }
  return estimates;
}

}  // namespace driftlab
