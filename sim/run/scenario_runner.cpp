// SPDX-License-Identifier: Apache-2.0
#include "sim/run/scenario_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <optional>

#include "estimators/planar_pose.h"
#include "estimators/random_stream.h"
#include "sim/config/clock_ns.h"
#include "sim/physics/command_script.h"
#include "sim/physics/drive_controller.h"
#include "sim/physics/model_odometry_encoders.h"
#include "sim/physics/physics_world.h"
#include "sim/physics/robot_body.h"
#include "sim/physics/laser_scanner.h"
#include "sim/physics/sonar_ring.h"
#include "sim/physics/wheel_encoders.h"
#include "sim/render/run_snapshot.h"
#include "sim/run/resident_memory.h"

namespace driftlab {

namespace {

// The record steps at which the scenario wants a snapshot.
std::vector<std::int64_t> snapshot_steps(const Scenario& scenario) {
  const std::int64_t record_every = scenario.steps_per_record();
  const std::int64_t total = scenario.total_steps();
  auto on_record = [&](double t_s) {
    const auto step = static_cast<std::int64_t>(std::llround(t_s / scenario.physics.step_s));
    return std::min(total, (step + record_every / 2) / record_every * record_every);
  };
  std::vector<std::int64_t> steps;
  for (const SnapshotTime& time : snapshot_times(scenario.snapshots, scenario.duration_s)) {
    steps.push_back(time.end ? total : on_record(time.t_s));
  }
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}


}  // namespace

// Long: the fixed-step loop, each step's events (encoders, sonar, laser,
// control, records, snapshots, kidnappings, Bullet) in the order they happen
// in a step, which is the order the results depend on.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  PhysicsWorld physics(scenario.world, scenario.physics);
  RobotBody robot(physics, scenario.robot, scenario.X_map_base_start, scenario.robot_errors);
  const DiffDriveGeometry nominal = scenario.odometry_geometry();
  WheelEncoders encoders(nominal.ticks_per_wheel_rev, nominal.wheel_radius_m, scenario.encoder_noise,
                         RandomStream(scenario.seed, "wheel_encoders"));
  std::optional<ModelOdometryEncoders> model_encoders;
  if (scenario.model_odometry) {
    model_encoders.emplace(scenario.robot.nominal_geometry(), *scenario.model_odometry, scenario.X_map_base_start,
                           RandomStream(scenario.seed, "wheel_encoders"));
  }
  DriveController controller(scenario.controller, nominal, scenario.robot.drive.max_wheel_speed_rad_s,
                             scenario.X_map_base_start);
  CommandScript script(scenario.commands, scenario.repeat_commands_from);
  // Rendering only when asked: a run without snapshots needs no GL context.
  OffscreenSnapshots offscreen;
  RecordOptions recording = options.recording;
  if (!recording.snapshots) recording.snapshots = &offscreen;
  EstimationSession session(scenario, true, recording);
  RunResult& result = session.result();

  // Goals, and the estimates that steer towards them.
  std::vector<std::size_t> goal_of_command(scenario.commands.size(), 0);
  for (std::size_t i = 0; i < scenario.commands.size(); ++i) {
    if (!scenario.commands[i].go_to) continue;
    goal_of_command[i] = result.goals.size();
    GoalResult goal;
    goal.artifact = scenario.commands[i].go_to->artifact;
    goal.X_map_goal = scenario.commands[i].go_to->X_map_goal;
    goal.position_error_m = goal.heading_error_rad = std::nan("");
    result.goals.push_back(goal);
  }
  const PoseSource estimate = [&](const std::string& name) {
    const PoseEstimator* estimator = session.find_estimator(name);
    return estimator ? estimator->pose_map_base() : controller.odometry();
  };

  const std::vector<std::int64_t> snapshots_at = snapshot_steps(scenario);
  std::size_t next_snapshot = 0;
  std::unique_ptr<SonarRing> sonar;
  if (scenario.sonar.enabled) {
    sonar = std::make_unique<SonarRing>(physics, scenario.robot, scenario.sonar, RandomStream(scenario.seed, "sonar"));
  }
  const std::int64_t sonar_every = scenario.steps_per_sonar_slot();
  std::unique_ptr<LaserScanner> laser;
  if (scenario.laser.enabled) {
    laser = std::make_unique<LaserScanner>(physics, scenario.robot, scenario.laser, RandomStream(scenario.seed, "laser"));
  }
  const std::int64_t laser_every = laser ? scenario.steps_per_laser_scan() : 1;

  const std::int64_t encoder_every = scenario.steps_per_encoder_sample();
  const std::int64_t control_every = scenario.steps_per_control_update();
  const std::int64_t record_every = scenario.steps_per_record();
  const std::int64_t total_steps = scenario.total_steps();
  const std::int64_t memory_every =
      scenario.memory_expectation
          ? std::max<std::int64_t>(1, std::llround(scenario.memory_expectation->every_s / scenario.physics.step_s))
          : 0;
  EncoderReading latest_reading;
  std::vector<std::int64_t> kidnap_steps;
  for (const Kidnapping& k : scenario.kidnappings) kidnap_steps.push_back(std::llround(k.at_s / scenario.physics.step_s));
  std::size_t next_kidnapping = 0;
  const double step_ns = scenario.physics.step_s * 1e9;
  std::int64_t step = 0;
  for (;; ++step) {
    // The clock counts whole nanoseconds, as ROS stamps do: a stamp survives a bag bit for bit.
    const double t_s = seconds_from_ns(std::llround(static_cast<double>(step) * step_ns));
    if (step % encoder_every == 0) {
      latest_reading = model_encoders ? model_encoders->sample(t_s, robot.X_map_base())
                                      : encoders.sample(t_s, robot.left_wheel_angle_rad(), robot.right_wheel_angle_rad());
      if (options.keep_encoder_readings) {
        result.encoder_readings.push_back(latest_reading);
        result.encoder_truth.push_back({t_s, robot.X_map_base()});
      }
      session.on_encoder(latest_reading);
    }
    if (sonar && step % sonar_every == 0) {
      const Eigen::Isometry3d X_map_base = robot.X_map_base_3d();
      SonarRecord record;
      record.reading = sonar->fire(t_s, X_map_base, &record.kind);
      const Eigen::Isometry3d X_map_sonar =
          X_map_base * scenario.robot.sonars[static_cast<std::size_t>(record.reading.transducer)].X_base_sonar;
      record.X_map_sonar = planar(X_map_sonar);
      session.on_sonar(record);
    }
    if (laser && step % laser_every == 0) {
      const Eigen::Isometry3d X_map_base = robot.X_map_base_3d();
      LaserScanRecord record;
      record.scan = laser->scan(t_s, X_map_base, &record.kinds);
      const Eigen::Isometry3d X_map_laser = X_map_base * scenario.robot.laser->X_base_laser;
      record.X_map_laser = planar(X_map_laser);
      session.on_laser_scan(record);
    }
    if (step % control_every == 0) {
      if (const auto reached = script.advance(t_s, controller, estimate)) {
        GoalResult& goal = result.goals[goal_of_command[*reached]];
        goal.reached = true;
        goal.reached_at_s = t_s;
        goal.X_map_truth = robot.X_map_base();
        goal.position_error_m = goal.X_map_truth.distance_to(goal.X_map_goal);
        goal.heading_error_rad = std::abs(wrap_angle(goal.X_map_truth.theta_rad - goal.X_map_goal.theta_rad));
      }
      const WheelSpeedSetpoints setpoints = controller.update(latest_reading);
      robot.set_wheel_speed_targets(setpoints.left_rad_s, setpoints.right_rad_s, static_cast<int>(control_every));
      if (options.wheel_setpoints) options.wheel_setpoints->push_back(setpoints);
    }
    // A tipped robot ends the run; looked for at the control rate, off the physics' hot path.
    const bool tipped = step % control_every == 0 && !robot.upright();
    const bool last = step == total_steps || tipped;
    if (step % record_every == 0 || last) {
      const Pose2 truth = robot.X_map_base();
      session.record(t_s, &truth);
      if (options.progress_sim_time_s) options.progress_sim_time_s->store(t_s, std::memory_order_relaxed);
    }
    if (memory_every > 0 && (step % memory_every == 0 || last)) result.memory.push_back({t_s, resident_memory_mb()});
    if (next_snapshot < snapshots_at.size() && (step == snapshots_at[next_snapshot] || last)) {
      session.take_snapshot(t_s);
      while (next_snapshot < snapshots_at.size() && snapshots_at[next_snapshot] <= step) ++next_snapshot;
    }
    if (last) {
      result.robot_tipped = tipped;
      result.sim_time_s = t_s;
      break;
    }
    while (next_kidnapping < scenario.kidnappings.size() && step == kidnap_steps[next_kidnapping]) {
      const Pose2 from = robot.X_map_base(), to = scenario.kidnappings[next_kidnapping].X_map_base_to;
      robot.teleport(to);
      char what[160];
      std::snprintf(what, sizeof what, "kidnapped: from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)", from.x_m, from.y_m,
                    from.theta_rad, to.x_m, to.y_m, to.theta_rad);
      session.add_event(t_s, "world", what);
      ++next_kidnapping;
    }
    physics.step();
    robot.after_step();
  }
  result.physics_steps = step;
  RunResult finished = session.finish();
  if (scenario.memory_expectation) finished.memory_check = check_memory(*scenario.memory_expectation, finished.memory);
  finished.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return finished;
}

}  // namespace driftlab
