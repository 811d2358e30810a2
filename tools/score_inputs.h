// SPDX-License-Identifier: Apache-2.0
// What `driftlab score` reads its trajectories and settings from: its
// options, and files, bags and run folders (sim/logs/trajectory_file.h).
#pragma once

#include <string>
#include <vector>

#include "sim/logs/trajectory_file.h"
#include "sim/logs/trajectory_score.h"

namespace driftlab {

struct ScoreCommandOptions {
  std::string truth;                   // a trajectory file, a bag, a run folder or a sweep folder written with --bag
  std::vector<std::string> estimates;  // trajectory files or bags; scoring a sweep, one folder of them (a file a run)
  std::string format = "auto";         // auto, tum, kitti, csv: of every file
  std::string align = "none";          // none, origin, se2, sim2
  std::string delta_unit = "frames";   // frames or m
  std::string expect_file;             // YAML: expect: {NAME: {METRIC: {min: a, max: b}}}, expect_sweep: {...}
  // Bags: the truth's topic (or tf frame pair, PARENT:CHILD), and the
  // estimates' topics (none: every /estimate/NAME topic, as driftlab's bags have them).
  std::string truth_topic = "/truth";
  std::string truth_tf;
  std::vector<std::string> topics;
  std::string name;        // what the one estimate of each file (or run) is scored as; empty: its stem (a sweep's: "estimate")
  bool localizes = false;  // the estimates localize: their convergence is reported and may be bounded
  std::string junit_file;
  std::string out_dir;     // scoring a sweep: the folder of its scores (sweep.json, sweep.csv), for compare
  ScoreSettings settings;
};

// The settings the options say (alignment, RPE's unit); std::invalid_argument
// for a fractional --delta in frames, or --offset with --estimate-offset.
ScoreSettings score_settings(const ScoreCommandOptions& options);

// The truth from a bag: its truth topic, or the --truth-tf frame pair.
TrajectoryFile read_truth_bag(const ScoreCommandOptions& options, const std::string& bag_path);
// The estimates at `path`: a bag's topics (--topic, else each /estimate/NAME),
// or one trajectory file.
std::vector<TrajectoryFile> read_estimates(const ScoreCommandOptions& options, const std::string& path);

}  // namespace driftlab
