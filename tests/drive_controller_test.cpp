// SPDX-License-Identifier: Apache-2.0
// The controller of §1.2.3 against a perfect kinematic robot: the wheels turn
// exactly as commanded and the encoders count them, so every difference from
// the setpoints is the controller's own.
#include "sim/physics/drive_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/physics/command_script.h"

namespace driftlab {
namespace {

DiffDriveGeometry geometry() {
  DiffDriveGeometry g;
  g.wheel_radius_m = 0.1;
  g.wheel_separation_m = 0.4;
  g.ticks_per_wheel_rev = 100000.0;
  return g;
}

class KinematicRobot {
 public:
  explicit KinematicRobot(ControllerSettings settings = {}, double max_wheel_speed = 20.0)
      : settings_(settings), controller_(settings, geometry(), max_wheel_speed, {}) {}

  // Runs `seconds` of control periods; returns the largest |commanded speed| seen.
  double run(double seconds, CommandScript* script = nullptr) {
    const double period = 1.0 / settings_.rate_hz;
    double fastest = 0.0;
    const int periods = static_cast<int>(std::lround(seconds / period));
    for (int i = 0; i < periods; ++i) {
      const double ticks_per_rad = geometry().ticks_per_wheel_rev / (2.0 * M_PI);
      const EncoderReading reading{t_, static_cast<std::int64_t>(std::floor(left_rad_ * ticks_per_rad)),
                                   static_cast<std::int64_t>(std::floor(right_rad_ * ticks_per_rad))};
      if (script) script->advance(t_, controller_);
      const double before = controller_.commanded_speed_m_s();
      last_ = controller_.update(reading);
      max_speed_change_ = std::max(max_speed_change_, std::abs(controller_.commanded_speed_m_s() - before));
      left_rad_ += last_.left_rad_s * period;
      right_rad_ += last_.right_rad_s * period;
      fastest = std::max(fastest, std::abs(controller_.commanded_speed_m_s()));
      t_ += period;
    }
    return fastest;
  }

  // Distance and turn actually rolled by the wheels.
  double distance_m() const { return 0.5 * (left_rad_ + right_rad_) * geometry().wheel_radius_m; }
  double turn_rad() const { return (right_rad_ - left_rad_) * geometry().wheel_radius_m / geometry().wheel_separation_m; }

  DriveController& controller() { return controller_; }
  const WheelSpeedSetpoints& last() const { return last_; }
  double max_speed_change() const { return max_speed_change_; }
  double t() const { return t_; }

 private:
  ControllerSettings settings_;
  DriveController controller_;
  double left_rad_ = 0.0, right_rad_ = 0.0, t_ = 0.0;
  double max_speed_change_ = 0.0;
  WheelSpeedSetpoints last_;
};

TEST(DriveController, MoveTravelsTheDistanceWithinToleranceAndStops) {
  KinematicRobot robot;
  robot.controller().move(1.5);
  const double fastest = robot.run(10.0);
  EXPECT_NEAR(robot.distance_m(), 1.5, ControllerSettings{}.position_tolerance_m + 1e-4);
  EXPECT_TRUE(robot.controller().motion_done());
  EXPECT_EQ(robot.last().left_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(fastest, ControllerSettings{}.max_speed_m_s);
  EXPECT_NEAR(robot.turn_rad(), 0.0, 1e-12);
}

TEST(DriveController, SpeedChangesRespectTheAccelerationLimit) {
  ControllerSettings settings;
  KinematicRobot robot(settings);
  robot.controller().speed(0.5);
  robot.run(0.5);
  EXPECT_NEAR(robot.controller().commanded_speed_m_s(), 0.25, 1e-12);  // 0.5 m/s² for 0.5 s
  EXPECT_FALSE(robot.controller().motion_done());
  robot.run(1.0);
  EXPECT_DOUBLE_EQ(robot.controller().commanded_speed_m_s(), 0.5);
  EXPECT_TRUE(robot.controller().motion_done());
  EXPECT_LE(robot.max_speed_change(), settings.accel_m_s2 / settings.rate_hz + 1e-15);
}

TEST(DriveController, TurnRotatesByTheAngleInPlace) {
  KinematicRobot robot;
  robot.controller().turn(-M_PI / 2.0);
  robot.run(5.0);
  EXPECT_NEAR(robot.turn_rad(), -M_PI / 2.0, ControllerSettings{}.heading_tolerance_rad + 1e-4);
  EXPECT_NEAR(robot.distance_m(), 0.0, 1e-12);
  EXPECT_TRUE(robot.controller().motion_done());
}

TEST(DriveController, TurnToTakesTheShortWayAcrossPi) {
  // From heading 0 turn to 3 rad, then to -3 rad: the second turn is 2π − 6 ≈ 0.28 rad, not −6 rad.
  KinematicRobot robot;
  robot.controller().turnto(3.0);
  robot.run(6.0);
  const double after_first = robot.turn_rad();
  robot.controller().turnto(-3.0);
  robot.run(3.0);
  EXPECT_NEAR(after_first, 3.0, 0.003);
  EXPECT_NEAR(robot.turn_rad() - after_first, 2.0 * M_PI - 6.0, 0.004);
  EXPECT_NEAR(wrap_angle(robot.controller().odometry().theta_rad), -3.0, 0.003);
}

TEST(DriveController, ANewCommandInterruptsAndSwitchesTheRegime) {
  // Cruise at 0.3 m/s, then `move 0.5` from where the robot is at that moment.
  KinematicRobot robot;
  robot.controller().speed(0.3);
  robot.run(2.0);
  const double at_switch = robot.distance_m();
  robot.controller().move(0.5);
  robot.run(5.0);
  EXPECT_NEAR(robot.distance_m() - at_switch, 0.5, 0.003);
  EXPECT_TRUE(robot.controller().motion_done());
  // And a rotation command leaves translation alone: an arc.
  robot.controller().speed(0.2);
  robot.controller().rotate(0.5);
  robot.run(2.0);
  EXPECT_NEAR(robot.last().right_rad_s - robot.last().left_rad_s, 0.5 * 0.4 / 0.1, 1e-12);
  EXPECT_NEAR(robot.last().right_rad_s + robot.last().left_rad_s, 2.0 * 0.2 / 0.1, 1e-12);
}

TEST(DriveController, WheelSpeedsAreScaledTogetherToTheMaximum) {
  // 0.5 m/s and 1 rad/s on a 0.4 m axle want (0.5 ∓ 0.2)/0.1 = 3 and 7 rad/s;
  // a 3 rad/s limit scales both by 3/7, keeping the curvature.
  ControllerSettings settings;
  settings.accel_m_s2 = 100.0;
  settings.rot_accel_rad_s2 = 100.0;
  KinematicRobot robot(settings, 3.0);
  robot.controller().speed(0.5);
  robot.controller().rotate(1.0);
  robot.run(0.1);
  EXPECT_NEAR(robot.last().left_rad_s, 9.0 / 7.0, 1e-12);
  EXPECT_NEAR(robot.last().right_rad_s, 3.0, 1e-12);
}

TEST(CommandScript, AfterPreviousWaitsForTheMotionToFinish) {
  ScriptCommand first;
  first.trigger = ScriptCommand::Trigger::kAtTime;
  first.at_s = 1.0;
  first.translation = TranslationCommand{TranslationCommand::Kind::kMove, 0.5};
  ScriptCommand second;
  second.trigger = ScriptCommand::Trigger::kAfterPrevious;
  second.delay_s = 0.5;
  second.rotation = RotationCommand{RotationCommand::Kind::kTurn, 1.0};
  CommandScript script({first, second});
  KinematicRobot robot;
  robot.run(1.0, &script);
  EXPECT_EQ(script.issued(), 0u);  // t < 1 s
  robot.run(0.05, &script);
  EXPECT_EQ(script.issued(), 1u);
  // The move takes 0.5 m at up to 0.5 m/s with 0.5 m/s² ramps: about 2 s.
  robot.run(1.5, &script);
  EXPECT_EQ(script.issued(), 1u);
  EXPECT_NEAR(robot.turn_rad(), 0.0, 1e-12);
  robot.run(5.0, &script);
  EXPECT_TRUE(script.finished());
  EXPECT_NEAR(robot.distance_m(), 0.5, 0.003);
  EXPECT_NEAR(robot.turn_rad(), 1.0, 0.003);
}

TEST(CommandScript, GotoTurnsDrivesAndFacesTheGoalOnTheEstimate) {
  // A goal at (1, 1) facing −x, steered on the controller's odometry of a
  // perfect robot: aim (45°), drive √2 m, face (turn to π).
  ScriptCommand go;
  go.trigger = ScriptCommand::Trigger::kAtTime;
  go.go_to = GotoCommand{"p", {}, {1.0, 1.0, M_PI}, ""};
  CommandScript script({go});
  KinematicRobot robot;
  std::optional<std::size_t> reached;
  const double period = 1.0 / ControllerSettings{}.rate_hz;
  for (int i = 0; i < 3000 && !reached; ++i) {
    reached = script.advance(robot.t(), robot.controller());
    robot.run(period);
  }
  ASSERT_TRUE(reached.has_value());
  EXPECT_EQ(*reached, 0u);
  EXPECT_TRUE(script.finished());
  const Pose2 end = robot.controller().odometry();
  EXPECT_NEAR(end.x_m, 1.0, 0.01);
  EXPECT_NEAR(end.y_m, 1.0, 0.01);
  EXPECT_NEAR(std::abs(end.theta_rad), M_PI, 0.005);
}

TEST(CommandScript, ARepeatingScriptGoesBackToItsRepeatEntryForEver) {
  // move 0.5 m, then (turn 1 rad, move 0.5 m) over and over.
  ScriptCommand first;
  first.trigger = ScriptCommand::Trigger::kAtTime;
  first.at_s = 0.5;
  first.translation = TranslationCommand{TranslationCommand::Kind::kMove, 0.5};
  ScriptCommand turn;
  turn.trigger = ScriptCommand::Trigger::kAfterPrevious;
  turn.rotation = RotationCommand{RotationCommand::Kind::kTurn, 1.0};
  ScriptCommand move = first;
  move.trigger = ScriptCommand::Trigger::kAfterPrevious;
  CommandScript script({first, turn, move}, 1);
  KinematicRobot robot;
  robot.run(60.0, &script);
  EXPECT_FALSE(script.finished());
  ASSERT_GE(script.repeats(), 3u);
  // The R-th repeat starts once pass R's move is issued: by then the first
  // move and R − 1 passes have finished (0.5 m each), and R turns of 1 rad;
  // at most one more move and one more turn are under way.
  const double repeats = static_cast<double>(script.repeats());
  EXPECT_GE(robot.distance_m(), 0.5 * repeats - 0.01);
  EXPECT_LE(robot.distance_m(), 0.5 * (repeats + 1) + 0.01);
  EXPECT_GE(robot.turn_rad(), repeats - 0.01);
  EXPECT_LE(robot.turn_rad(), repeats + 1 + 0.01);

  EXPECT_THROW(CommandScript({first, turn}, 0), std::invalid_argument);  // an `at` entry cannot repeat
  EXPECT_THROW(CommandScript({first, turn}, 2), std::invalid_argument);
}

TEST(CommandScript, ALoopOfCommandsThatTakeNoTimeDoesNotSpin) {
  ScriptCommand stop;
  stop.trigger = ScriptCommand::Trigger::kAfterPrevious;
  stop.translation = TranslationCommand{TranslationCommand::Kind::kSpeed, 0.0};
  CommandScript script({stop}, 0);
  KinematicRobot robot;
  robot.run(1.0, &script);  // returns: at most one pass a control period
  EXPECT_LE(script.repeats(), 101u);
}

}  // namespace
}  // namespace driftlab
