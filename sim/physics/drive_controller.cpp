// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/drive_controller.h"

#include <algorithm>
#include <cmath>

namespace driftlab {

DriveController::DriveController(const ControllerSettings& settings, const DiffDriveGeometry& nominal,
                                 double max_wheel_speed_rad_s, const Pose2& X_map_base_start)
    : settings_(settings),
      nominal_(nominal),
      max_wheel_speed_rad_s_(max_wheel_speed_rad_s),
      period_s_(1.0 / settings.rate_hz),
      odometry_("controller_odometry", nominal, X_map_base_start, OdometryIntegration::kArc),
      heading_unwrapped_rad_(X_map_base_start.theta_rad),
      last_odometry_(X_map_base_start) {
  // Like a Pioneer after power-on, the rotation channel holds the start
  // heading: a move with no turn before it keeps its heading by odometry.
  rotation_.regime = Regime::kPosition;
  rotation_.setpoint = heading_unwrapped_rad_;
}

void DriveController::speed(double v_m_s) {
  translation_.regime = Regime::kVelocity;
  translation_.setpoint = std::clamp(v_m_s, -settings_.max_speed_m_s, settings_.max_speed_m_s);
  translation_.done = false;
}

void DriveController::move(double d_m) {
  translation_.regime = Regime::kPosition;
  translation_.setpoint = travelled_signed_m_ + d_m;
  translation_.done = false;
}

void DriveController::rotate(double omega_rad_s) {
  rotation_.regime = Regime::kVelocity;
  rotation_.setpoint = std::clamp(omega_rad_s, -settings_.max_rot_speed_rad_s, settings_.max_rot_speed_rad_s);
  rotation_.done = false;
}

void DriveController::turn(double delta_rad) {
  rotation_.regime = Regime::kPosition;
  rotation_.setpoint = heading_unwrapped_rad_ + delta_rad;
  rotation_.done = false;
}

void DriveController::turnto(double heading_rad) {
  turn(wrap_angle(heading_rad - odometry_.pose_map_base().theta_rad));
}

void DriveController::stop() {
  speed(0.0);
  rotate(0.0);
}

void DriveController::update_channel(Channel& channel, double coordinate, double max_speed,
                                     double accel, double tolerance) const {
  double wanted = channel.setpoint;
  if (channel.regime == Regime::kPosition) {
    const double remaining = channel.setpoint - coordinate;
    // The fastest speed from which the channel can still stop at the goal.
    wanted = std::copysign(std::min(max_speed, std::sqrt(2.0 * accel * std::abs(remaining))), remaining);
    if (std::abs(remaining) <= tolerance) wanted = 0.0;
  }
  const double max_change = accel * period_s_;
  channel.command += std::clamp(wanted - channel.command, -max_change, max_change);
  if (channel.regime == Regime::kPosition) {
    if (std::abs(channel.setpoint - coordinate) <= tolerance && channel.command == 0.0) channel.done = true;
  } else if (channel.command == channel.setpoint) {
    channel.done = true;
  }
}

WheelSpeedSetpoints DriveController::update(const EncoderReading& reading) {
  odometry_.on_encoder(reading);
  const Pose2 now = odometry_.pose_map_base();
  // The signed path coordinate advances along the robot's own x axis.
  const Pose2 step = last_odometry_.between(now);
  travelled_signed_m_ += step.x_m;
  heading_unwrapped_rad_ += step.theta_rad;
  last_odometry_ = now;

  update_channel(translation_, travelled_signed_m_, settings_.max_speed_m_s, settings_.accel_m_s2,
                 settings_.position_tolerance_m);
  update_channel(rotation_, heading_unwrapped_rad_, settings_.max_rot_speed_rad_s,
                 settings_.rot_accel_rad_s2, settings_.heading_tolerance_rad);

  const double half_track = 0.5 * nominal_.wheel_separation_m;
  double left = (translation_.command - rotation_.command * half_track) / nominal_.wheel_radius_m;
  double right = (translation_.command + rotation_.command * half_track) / nominal_.wheel_radius_m;
  const double fastest = std::max(std::abs(left), std::abs(right));
  if (fastest > max_wheel_speed_rad_s_) {
    left *= max_wheel_speed_rad_s_ / fastest;
    right *= max_wheel_speed_rad_s_ / fastest;
  }
  return {left, right};
}

}  // namespace driftlab
