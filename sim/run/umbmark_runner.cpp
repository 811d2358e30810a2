// SPDX-License-Identifier: Apache-2.0
#include "sim/run/umbmark_runner.h"

#include <cmath>
#include <stdexcept>

#include "sim/run/scenario_runner.h"

namespace driftlab {

namespace {

// move L, turn ±90°, four times, each when the previous motion is done.
std::vector<ScriptCommand> square(double side_m, bool clockwise) {
  std::vector<ScriptCommand> commands;
  for (int leg = 0; leg < 4; ++leg) {
    ScriptCommand move;
    if (leg == 0) {
      move.trigger = ScriptCommand::Trigger::kAtTime;
      move.at_s = 1.0;
    } else {
      move.trigger = ScriptCommand::Trigger::kAfterPrevious;
      move.delay_s = 0.5;
    }
    move.translation = TranslationCommand{TranslationCommand::Kind::kMove, side_m};
    commands.push_back(move);
    ScriptCommand turn;
    turn.trigger = ScriptCommand::Trigger::kAfterPrevious;
    turn.delay_s = 0.5;
    turn.rotation = RotationCommand{RotationCommand::Kind::kTurn, clockwise ? -M_PI / 2.0 : M_PI / 2.0};
    commands.push_back(turn);
  }
  return commands;
}

// Long enough for the square at the controller's limits, with room to settle.
double square_duration_s(const Scenario& s, double side_m) {
  const ControllerSettings& c = s.controller;
  const double leg = side_m / c.max_speed_m_s + c.max_speed_m_s / c.accel_m_s2;
  const double turn = (M_PI / 2.0) / c.max_rot_speed_rad_s + c.max_rot_speed_rad_s / c.rot_accel_rad_s2;
  return 1.0 + 4.0 * (leg + turn + 1.0) * 1.5 + 5.0;
}

}  // namespace

UmbmarkSession run_umbmark_session(const Scenario& scenario, const UmbmarkSettings& settings) {
  if (!(settings.side_m > 0.0) || settings.runs < 1) throw std::invalid_argument("umbmark: side > 0 and runs >= 1 needed");
  UmbmarkSession session;
  for (const bool clockwise : {true, false}) {
    for (int k = 0; k < settings.runs; ++k) {
      Scenario run = scenario;
      run.seed = scenario.seed + static_cast<std::uint64_t>(k);
      run.commands = square(settings.side_m, clockwise);
      run.kidnappings.clear();
      run.snapshots.clear();
      run.expectations.clear();
      run.duration_s = square_duration_s(scenario, settings.side_m);
      if (clockwise) run.X_map_base_start = scenario.X_map_base_start.compose({0.0, settings.side_m, 0.0});
      const RunResult result = run_scenario(run);
      if (result.robot_tipped) throw std::runtime_error("umbmark: the robot tipped over (seed " + std::to_string(run.seed) + ")");
      const Pose2 stop = run.X_map_base_start.between(result.truth.back().pose);
      session.stops.push_back({clockwise, stop.x_m, stop.y_m});
    }
  }
  session.result = umbmark(session.stops, settings.side_m, scenario.odometry_geometry().wheel_separation_m);
  return session;
}

UmbmarkOutcome run_umbmark(const Scenario& scenario, const UmbmarkSettings& settings) {
  UmbmarkOutcome outcome;
  outcome.before = run_umbmark_session(scenario, settings);
  // The correction is relative to the odometry the test ran with.
  Scenario corrected = scenario;
  corrected.odometry_left_wheel_scale *= outcome.before.result.left_wheel_scale;
  corrected.odometry_right_wheel_scale *= outcome.before.result.right_wheel_scale;
  corrected.odometry_wheel_separation_scale *= outcome.before.result.wheel_separation_scale;
  outcome.after = run_umbmark_session(corrected, settings);
  outcome.improvement = outcome.before.result.e_max_systematic_m / outcome.after.result.e_max_systematic_m;
  return outcome;
}

}  // namespace driftlab
