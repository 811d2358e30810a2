// SPDX-License-Identifier: Apache-2.0
// The robot's motion controller, after §1.2.3 of the notes (Table 1.1): two
// independent channels, translation and rotation, each driven either by a
// velocity setpoint (speed v, rotate ω) or a position setpoint (move d,
// turn Δφ, turnto φ). A new command on a channel interrupts the old one and may
// switch the channel's regime. The rotation channel starts by holding the
// start heading (a position setpoint), as a Pioneer does after power-on, so a
// move before any turn keeps its heading. Position setpoints are measured with the
// robot's own odometry, as on a Pioneer: the controller sees only encoder
// ticks, so a slipping wheel fools it exactly as it fools dead reckoning.
//
// Each update (the controller's rate, default 100 Hz) closes the position
// loops on the latest encoder reading, shapes both channels' velocities with
// the acceleration limits, and turns them into wheel-speed setpoints for the
// motors, scaled down together when either wheel would exceed its maximum.
#pragma once

#include <string>

#include "estimators/dead_reckoning.h"
#include "estimators/diff_drive_geometry.h"
#include "estimators/encoder_reading.h"

namespace driftlab {

struct ControllerSettings {
  double rate_hz = 100.0;
  double max_speed_m_s = 0.5;          // translation limit of position moves and speed commands
  double max_rot_speed_rad_s = 1.0;    // rotation limit of turns and rotate commands
  double accel_m_s2 = 0.5;             // translational acceleration limit
  double rot_accel_rad_s2 = 2.0;       // rotational acceleration limit
  double position_tolerance_m = 0.002; // a move is done within this distance of its goal
  double heading_tolerance_rad = 0.002;
};

struct WheelSpeedSetpoints {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

class DriveController {
 public:
  DriveController(const ControllerSettings& settings, const DiffDriveGeometry& nominal,
                  double max_wheel_speed_rad_s, const Pose2& X_map_base_start);

  // Translation channel.
  void speed(double v_m_s);   // hold a forward velocity
  void move(double d_m);      // travel d from the current odometric position, then stop
  // Rotation channel.
  void rotate(double omega_rad_s);  // hold a rotational velocity
  void turn(double delta_rad);      // turn by Δφ from the current odometric heading
  void turnto(double heading_rad);  // turn the shortest way to an odometric heading
  // Both channels to a zero velocity setpoint.
  void stop();

  // One control period on the latest encoder reading.
  WheelSpeedSetpoints update(const EncoderReading& reading);

  // True when both channels have reached their setpoints: position setpoints
  // reached and the robot stopped on that channel, velocity setpoints attained.
  bool motion_done() const { return translation_.done && rotation_.done; }
  double commanded_speed_m_s() const { return translation_.command; }
  double commanded_rot_speed_rad_s() const { return rotation_.command; }
  // The controller's own odometry (X_map_base as the robot believes it).
  Pose2 odometry() const { return odometry_.pose_map_base(); }

 private:
  enum class Regime { kVelocity, kPosition };
  struct Channel {
    Regime regime = Regime::kVelocity;
    double setpoint = 0.0;  // velocity, or goal of the odometric coordinate
    double command = 0.0;   // velocity commanded in the last update
    bool done = true;
  };
  // Velocity for one channel this period: a trapezoidal profile towards a
  // position goal, or the velocity setpoint, limited in speed and acceleration.
  void update_channel(Channel& channel, double coordinate, double max_speed, double accel,
                      double tolerance) const;

  ControllerSettings settings_;
  DiffDriveGeometry nominal_;
  double max_wheel_speed_rad_s_;
  double period_s_;
  DeadReckoning odometry_;
  double travelled_signed_m_ = 0.0;  // signed odometric path coordinate
  double heading_unwrapped_rad_;     // odometric heading without wrapping
  Pose2 last_odometry_;
  Channel translation_;
  Channel rotation_;
};

}  // namespace driftlab
