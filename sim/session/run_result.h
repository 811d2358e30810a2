// SPDX-License-Identifier: Apache-2.0
// What a simulated run or a log replay produces: the truth and every estimate
// at each record, with their scores, and what happened on the way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimators/encoder_reading.h"
#include "estimators/laser_beam_model.h"
#include "estimators/laser_scan.h"
#include "estimators/sampled_pose.h"
#include "estimators/sonar_reading.h"
#include "estimators/trajectory.h"
#include "estimators/trajectory_metrics.h"
#include "estimators/sonar_model.h"

namespace driftlab {

struct EstimateResult {
  std::string name;
  bool localizes = false;  // mcl, or `localizes: true`: its convergence is worth reporting
  Trajectory trajectory;
  // One per trajectory sample for estimators with a covariance, else empty.
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<double> nees;  // per sample, NaN where the covariance is singular
  // One per trajectory sample for estimators with a sample set: its size then.
  std::vector<std::size_t> sample_counts;
  // One per trajectory sample for a heaviest-cluster estimate: its clusters then.
  std::vector<ClusterSummary> clusters;
  TrajectoryMetrics metrics;
  std::string diagnostics;  // PoseEstimator::diagnostics() at the end: the run folder's <name>.log
};

// How close a goto command got the robot to its goal, by ground truth.
struct GoalResult {
  std::string artifact;
  Pose2 X_map_goal;
  bool reached = false;  // the goto's last leg finished before the run ended
  double reached_at_s = 0.0;
  Pose2 X_map_truth;     // where the robot really was then
  double position_error_m = 0.0;   // NaN when not reached
  double heading_error_rad = 0.0;  // |wrapped|, NaN when not reached
};

// A sonar reading with what produced it and where the transducer was.
struct SonarRecord {
  SonarReading reading;
  SonarReturnKind kind = SonarReturnKind::kMaxRange;
  Pose2 X_map_sonar;  // true pose of the transducer when it fired
};

// A laser scan with what produced each reading and where the scanner was.
struct LaserScanRecord {
  LaserScan scan;
  std::vector<LaserReturnKind> kinds;  // one a beam; empty in a replay
  Pose2 X_map_laser;  // true pose of the scanner at the scan (a replay's: its truth's, when known)
};

struct Snapshot {
  std::string file_name;  // snapshot_t0012.5.png
  double t_s = 0.0;
  std::string png;        // the file's bytes
  double render_ms = 0.0; // wall time of the rendering, PNG encoding aside
};

// Something that happened during a run: a world event (a kidnapping) or an
// estimator's (a recovery), in the run folder's metrics.json and the summary.
struct RunEvent {
  double t_s = 0.0;
  std::string source;  // "world" or an estimator's name
  std::string what;
};

// The process's resident memory at a simulated time (not part of the hash).
struct MemorySample {
  double t_s = 0.0;
  double resident_mb = 0.0;
};

// A run's memory judged against its scenario's expect_memory (check_memory
// and describe() are in sim/run/resident_memory).
struct MemoryOutcome {
  double base_mb = 0.0;   // the first sample at or after after_s
  double peak_mb = 0.0;   // the largest from then on
  double growth = 0.0;    // peak / base - 1
  double max_growth = 0.0;
  bool passed = false;
  // "memory: 61.2 MB at 3600 s, at most 61.9 MB after (+1.1%), expected <= +5% (scenarios/soak.yaml:40:16)"
  std::string describe() const;
  std::string where;  // the scenario line of the bound
  double after_s = 0.0;
};

struct RunResult {
  std::string scenario_name;
  std::uint64_t seed = 0;
  Trajectory truth;
  std::vector<EstimateResult> estimates;
  std::vector<GoalResult> goals;  // one per goto command, in script order
  std::vector<Snapshot> snapshots;
  std::vector<SonarRecord> sonar;  // every reading, in time order
  std::vector<LaserScanRecord> laser;  // every scan, in time order
  std::vector<RunEvent> events;    // in time order
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;  // measured, for the real-time factor only
  std::int64_t physics_steps = 0;
  std::size_t records = 0;  // record instants, kept or not (RecordOptions::keep_last)
  // Records at which some estimate (pose or covariance) was NaN or infinite:
  // any fails the run.
  std::size_t non_finite_records = 0;
  std::vector<MemorySample> memory;        // with the scenario's expect_memory
  std::optional<MemoryOutcome> memory_check;  // the same
  std::uint64_t trajectory_hash = 0;  // over truth then each estimate, in order
  bool robot_tipped = false;          // the run stopped early: the chassis tipped over
  // Every encoder sample and the true pose then, kept only when asked (a
  // recorded log: truth at the odometry's own rate needs no interpolation).
  std::vector<EncoderReading> encoder_readings;
  Trajectory encoder_truth;

  double real_time_factor() const { return wall_time_s > 0.0 ? sim_time_s / wall_time_s : 0.0; }
};

}  // namespace driftlab
