// SPDX-License-Identifier: Apache-2.0
// The simulated robot in a PhysicsWorld: the chassis as one rigid body (its
// fixed links merged, the caster a frictionless sphere), and two wheel bodies
// on hinge constraints whose motors drive them. Slip is whatever the contact
// solver makes of motor torque against floor friction.
//
// The wheels collide as spheres of the tyre radius, against the floor only: a
// sphere touches a plane at one point straight under its centre, on the tyre's
// centre line, as a real pneumatic tyre does. A Bullet cylinder touches at its
// rim edges instead, which changes the effective axle length from contact to
// contact and shows up as scrub and slip even when turning in place.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "estimators/pose2.h"
#include "sim/physics/physics_settings.h"
#include "sim/physics/physics_world.h"
#include "sim/model/robot_description.h"

class btCollisionShape;
class btCompoundShape;
class btHingeConstraint;
class btRigidBody;

namespace driftlab {

class RobotBody {
 public:
  RobotBody(PhysicsWorld& physics, const RobotDescription& robot, const Pose2& X_map_base_start,
            const RobotBuildErrors& errors = {});
  ~RobotBody();
  RobotBody(const RobotBody&) = delete;
  RobotBody& operator=(const RobotBody&) = delete;

  // Motor setpoints for the wheels' angular velocity (forward positive),
  // clamped to the drive's maximum wheel speed. Each motor reaches its setpoint
  // within the torque limit: Bullet's hinge motor is the motor driver's speed
  // loop, solved implicitly every physics step. With ramp_steps > 1 the driver
  // slews linearly from its present setpoint to the new one over that many
  // steps (a controller slower than the physics gets a smooth profile rather
  // than a staircase, whose steps made Bullet's single-direction contact
  // friction yaw a robot with mismatched tyres by 0.3° a stop, measured).
  void set_wheel_speed_targets(double left_rad_s, double right_rad_s, int ramp_steps = 1);
  // Must follow every PhysicsWorld::step(): accumulates the wheel angles and
  // advances the setpoint ramp.
  void after_step();

  // Cumulative rotation of each wheel relative to the chassis since the start.
  double left_wheel_angle_rad() const { return wheel_angle_rad_[0]; }
  double right_wheel_angle_rad() const { return wheel_angle_rad_[1]; }
  // The actual tyre radii (nominal radius times the build error scale).
  double left_wheel_radius_m() const { return wheel_radius_m_[0]; }
  double right_wheel_radius_m() const { return wheel_radius_m_[1]; }

  // Ground truth: base_link in the map frame, and its planar projection.
  Eigen::Isometry3d X_map_base_3d() const;
  Pose2 X_map_base() const;
  // Kidnapping: lifts the robot and sets it down with base_link at `X_map_base`
  // (same height, level), every body at rest. The wheels keep their angles
  // relative to the chassis, so the encoders see nothing.
  void teleport(const Pose2& X_map_base);
  // False once the chassis has tipped more than 45° from upright.
  bool upright() const;

  const RobotDescription& description() const { return robot_; }

 private:
  PhysicsWorld& physics_;
  RobotDescription robot_;
  Eigen::Isometry3d X_base_body_;  // chassis body frame (centre of mass, principal axes) in base_link
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::unique_ptr<btRigidBody> chassis_;
  std::unique_ptr<btRigidBody> wheels_[2];
  std::unique_ptr<btHingeConstraint> hinges_[2];
  double wheel_radius_m_[2] = {0.0, 0.0};
  double wheel_angle_rad_[2] = {0.0, 0.0};
  double last_hinge_angle_rad_[2] = {0.0, 0.0};
  double motor_setpoint_rad_s_[2] = {0.0, 0.0};  // applied this step
  double motor_ramp_rad_s_[2] = {0.0, 0.0};      // change per step while ramping
  int ramp_steps_left_ = 0;

  void advance_ramp();
};

}  // namespace driftlab
