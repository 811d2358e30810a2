// Runs a scenario headless in simulated time: a fixed-step lock-step loop of
// physics, encoders, controller and estimators, recording ground truth and
// every estimate at the record period, then scoring each estimate.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimators/pose_estimator.h"
#include "estimators/trajectory.h"
#include "estimators/trajectory_metrics.h"
#include "sim/scenario.h"

namespace driftlab {

struct EstimateResult {
  std::string name;
  bool localizes = false;  // reads the map (mcl): its convergence is worth reporting
  Trajectory trajectory;
  // One per trajectory sample for estimators with a covariance, else empty.
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<double> nees;  // per sample, NaN where the covariance is singular
  TrajectoryMetrics metrics;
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

struct RunResult {
  std::string scenario_name;
  std::uint64_t seed = 0;
  Trajectory truth;
  std::vector<EstimateResult> estimates;
  std::vector<GoalResult> goals;  // one per goto command, in script order
  std::vector<Snapshot> snapshots;
  std::vector<SonarRecord> sonar;  // every reading, in time order
  std::vector<RunEvent> events;    // in time order
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;  // measured, for the real-time factor only
  std::int64_t physics_steps = 0;
  std::uint64_t trajectory_hash = 0;  // over truth then each estimate, in order
  bool robot_tipped = false;          // the run stopped early: the chassis tipped over
  // The motor setpoints of every control update, kept only when asked (the
  // bench replays them through a bare physics loop).
  std::vector<WheelSpeedSetpoints> wheel_setpoints;
  // Every encoder sample and the true pose then, kept only when asked (a
  // recorded log: truth at the odometry's own rate needs no interpolation).
  std::vector<EncoderReading> encoder_readings;
  Trajectory encoder_truth;

  double real_time_factor() const { return wall_time_s > 0.0 ? sim_time_s / wall_time_s : 0.0; }
};

// The estimators a scenario asks for, starting from its start pose with the
// robot's nominal geometry.
std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const Scenario& scenario);

struct RunOptions {
  bool keep_wheel_setpoints = false;
  bool keep_encoder_readings = false;  // for `driftlab run --record`
};

RunResult run_scenario(const Scenario& scenario, const RunOptions& options = {});

// A result with one empty estimate per estimator, named as they are.
RunResult start_run_result(const Scenario& scenario, const std::vector<std::unique_ptr<PoseEstimator>>& estimators);
// Appends every estimator's current estimate (and covariance, if it keeps one) at t_s.
void record_estimates(const std::vector<std::unique_ptr<PoseEstimator>>& estimators, double t_s, RunResult* result);
// Appends what each estimator reports it did (EstimatorEvent) to the run's events.
void add_estimator_events(const std::vector<std::unique_ptr<PoseEstimator>>& estimators, RunResult* result);

// What a run and a log replay do at the end: sorts the events, scores every
// estimate against the truth (all metrics NaN without one) and computes the
// trajectory hash over truth, estimates, covariances and sonar readings.
void score_run(RunResult* result);

}  // namespace driftlab
