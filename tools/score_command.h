// SPDX-License-Identifier: Apache-2.0
// `driftlab score TRUTH ESTIMATE...`: trajectories made outside driftlab
// (TUM, KITTI, CSV, or a run folder's) scored against the truth with evo's
// association, alignment, APE and RPE, and driftlab's own metrics, each
// estimate gated by the bounds of an `expect:` file.
#pragma once

#include <string>
#include <vector>

#include "sim/logs/trajectory_score.h"

namespace driftlab {

struct ScoreCommandOptions {
  std::string truth;                   // a trajectory file, or a run folder (then its estimates by default)
  std::vector<std::string> estimates;  // trajectory files
  std::string format = "auto";         // auto, tum, kitti, csv: of every file
  std::string align = "none";          // none, origin, se2, sim2
  std::string delta_unit = "frames";   // frames or m
  std::string expect_file;             // YAML: expect: {NAME: {METRIC: {min: a, max: b}}}
  // Bags: the truth's topic (or tf frame pair, PARENT:CHILD), and the
  // estimates' topics (none: every /estimate/NAME topic, as driftlab's bags have them).
  std::string truth_topic = "/truth";
  std::string truth_tf;
  std::vector<std::string> topics;
  ScoreSettings settings;
};

// Exit code: 0 scored (every bound held), 1 a bound missed, 2 bad input.
int score_command(const ScoreCommandOptions& options);

}  // namespace driftlab
