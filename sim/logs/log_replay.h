// SPDX-License-Identifier: Apache-2.0
// Log replay: the estimators of a config run over a recorded log instead of
// the simulator, scored against a recorded ground truth when one is given,
// into the same RunResult (and run folder) as a simulated run.
//
// A replay config is a scenario without the simulation (an EstimationSetup): name, robot (its
// geometry turns ticks into motion; its sonar mounts place the readings),
// world (optional: the map for mcl and snapshots), seed, start (default: the
// truth at the first odometry stamp, else the origin), odometry_calibration,
// sonar (the model, plus `file`), record, estimators, expect, snapshots; and
//   odometry: {file, format: ticks | increments | velocities | poses, max_gap_s: 1.0}
//   truth: {file, format: tum | plain, max_gap_s: 1.0, time_offset_s: 0}   (optional; the offset is
//          the truth's clock minus the odometry's, as driftlab fit estimates it)
//   end_s: T                                               (optional: the last record, default the last stamp)
// or, from a ROS bag (sim/logs/bag_log: which messages give what), `bag:`
// in place of `file:` (or once at the top, for every section without a file):
//   odometry: {bag, topic, format: velocities | increments | ticks, stamps: header | receive,
//              joints: [left, right], units: rad | ticks, max_gap_s}
//   sonar: {bag, topics: [...], transducers: {frame_id: index}, kind_topic, stamps, ...the model}
//   truth: {bag, topic | tf: {parent, child, topics: [/tf, /tf_static]}, stamps, max_gap_s}
// Paths are relative to the config. Estimates are recorded every
// record.period_s of log time, at the first odometry stamp on or after each
// point of that grid (with the stamp's own time), after the sonar readings of
// that stamp; with a truth, only where the truth covers the stamp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/logs/bag_log.h"
#include "sim/logs/odometry_log.h"
#include "sim/logs/truth_log.h"
#include "sim/session/estimation_session.h"
#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

struct ReplayConfig {
  EstimationSetup setup;  // source_file is the replay config
  std::string odometry_file;
  OdometryLogSettings odometry;
  std::string sonar_file;  // empty: no sonar readings
  std::string laser_file;  // empty: no laser scans
  std::string truth_file;  // empty: no ground truth, nothing scored
  // Each section's bag, instead of its file (empty: the file), and what to read there.
  std::string odometry_bag, sonar_bag, truth_bag, laser_bag;
  BagOdometrySource odometry_from_bag;
  BagSonarSource sonar_from_bag;
  BagLaserSource laser_from_bag;
  BagTruthSource truth_from_bag;
  bool has_truth() const { return !truth_file.empty() || !truth_bag.empty(); }
  TruthLogFormat truth_format = TruthLogFormat::kPlain;
  double truth_max_gap_s = 1.0;
  // The truth's clock minus the odometry's (truth.time_offset_s): a truth stamp t is odometry time t − offset.
  double truth_time_offset_s = 0.0;
  std::optional<double> end_s;
  SourcePosition end_where;  // of end_s, for the error when it lies outside the log
  bool start_given = false;
};

// Loads and validates a replay config and reads nothing else; throws ConfigError.
ReplayConfig load_replay_config(const std::string& path);

// About the most memory replay_log holds for its logs: each line of text
// becomes a parsed record and its reading, at most about eight times the text
// of a line of a dozen bytes.
constexpr double kReplayMemoryPerLogByte = 8.0;
// The bytes of text of the config's text logs (odometry, truth, sonar).
double replay_log_bytes(const ReplayConfig& config);
// About the most memory a decoded bag message and the record made from it hold.
constexpr double kReplayMemoryPerBagMessage = 512.0;
// The memory replay_log holds for the logs: their text's and their bag
// messages' (counted from each bag's index, which this opens).
double replay_log_memory_bytes(const ReplayConfig& config);

// The logs of a replay config, read with every rule (from files or a bag).
struct ReplayLogs {
  OdometryLog odometry;
  std::vector<SonarRecord> sonar;
  std::vector<LaserScanRecord> laser;
  Trajectory truth;  // empty without a truth
  std::size_t truth_dropped = 0;
};
// Throws ConfigError for a malformed log or bag.
ReplayLogs read_replay_logs(const ReplayConfig& config, bool with_sonar = true);

// The logs' truth stamps moved onto the odometry's clock: a truth clock
// offset_s ahead gives stamp t at odometry time t − offset_s.
void apply_truth_time_offset(double offset_s, Trajectory* truth);

// Reads the logs and replays them through one estimation session; throws
// ConfigError for a malformed log. `recording` as in a run: what to keep, the
// run folder to stream to, and what draws the snapshots (none: no snapshots).
RunResult replay_log(const ReplayConfig& config, const RecordOptions& recording = {});
// The same over logs already read for `config` (read_replay_logs's).
RunResult replay_log(const ReplayConfig& config, ReplayLogs logs, const RecordOptions& recording = {});

}  // namespace driftlab
