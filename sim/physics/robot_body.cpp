// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/robot_body.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>

#include "estimators/planar_pose.h"
#include "estimators/pose2.h"

namespace driftlab {

namespace {

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

Eigen::Isometry3d from_bt(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = B[r][c];
  }
  X.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return X;
}

Eigen::Isometry3d planar(const Pose2& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(pose.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  return X;
}

}  // namespace

// Long: the Bullet bodies and joints in the order Bullet needs them
// (chassis, wheels on their hinges and motors, caster), each owned here.
RobotBody::RobotBody(PhysicsWorld& physics, const RobotDescription& robot, const Pose2& X_map_base_start,
                     const RobotBuildErrors& errors)
    : physics_(physics), robot_(robot) {
  // Chassis body frame: centre of mass and principal axes of inertia, as Bullet requires.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(robot_.chassis_mass.inertia_com_kgm2);
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  X_base_body_ = Eigen::Isometry3d::Identity();
  X_base_body_.linear() = axes;
  X_base_body_.translation() = robot_.chassis_mass.p_base_com_m;
  const Eigen::Isometry3d X_body_base = X_base_body_.inverse();

  auto compound = std::make_unique<btCompoundShape>();
  for (const CollisionShape& part : robot_.chassis_shapes) {
    std::unique_ptr<btCollisionShape> shape;
    switch (part.kind) {
      case CollisionShape::Kind::kBox:
        shape = std::make_unique<btBoxShape>(btVector3(0.5 * part.box_size_m.x(), 0.5 * part.box_size_m.y(),
                                                       0.5 * part.box_size_m.z()));
        break;
      case CollisionShape::Kind::kCylinder:
        shape = std::make_unique<btCylinderShapeZ>(btVector3(part.radius_m, part.radius_m, 0.5 * part.length_m));
        break;
      case CollisionShape::Kind::kSphere:
        shape = std::make_unique<btSphereShape>(part.radius_m);
        break;
    }
    compound->addChildShape(to_bt(X_body_base * part.X_base_shape), shape.get());
    shapes_.push_back(std::move(shape));
  }
  const Eigen::Vector3d principal_inertia = principal.eigenvalues();
  const Eigen::Isometry3d X_map_base0 = planar(X_map_base_start);
  btRigidBody::btRigidBodyConstructionInfo chassis_info(
      robot_.chassis_mass.mass_kg, nullptr, compound.get(),
      btVector3(principal_inertia.x(), principal_inertia.y(), principal_inertia.z()));
  chassis_info.m_startWorldTransform = to_bt(X_map_base0 * X_base_body_);
  chassis_info.m_friction = 0.0;  // the chassis and swivel caster slide freely
  chassis_info.m_restitution = 0.0;
  shapes_.push_back(std::move(compound));
  chassis_ = std::make_unique<btRigidBody>(chassis_info);
  chassis_->setActivationState(DISABLE_DEACTIVATION);
  // Bullet's implicit gyroscopic term damps a spinning wheel's yaw and made a
  // spin in place turn 0.6% less than its wheels rolled (1.2% at 4 rad/s,
  // measured). The gyroscopic torque of a wheel is carried by its axle and
  // cannot move a planar robot, so the robot's bodies go without it.
  chassis_->setFlags(0);
  physics_.dynamics().addRigidBody(chassis_.get(), kChassisGroup, kFloorGroup | kObstacleGroup);

  const WheelDescription* wheel_descriptions[2] = {&robot_.left_wheel, &robot_.right_wheel};
  const double radius_scales[2] = {errors.left_wheel_radius_scale, errors.right_wheel_radius_scale};
  const double nominal_mid_y = 0.5 * (robot_.left_wheel.p_base_wheel_m.y() + robot_.right_wheel.p_base_wheel_m.y());
  for (int i = 0; i < 2; ++i) {
    const WheelDescription& wheel = *wheel_descriptions[i];
    wheel_radius_m_[i] = wheel.radius_m * radius_scales[i];
    // The built wheel: its centre moved out by the separation error and up by the radius error.
    Eigen::Vector3d p_base_wheel = wheel.p_base_wheel_m;
    p_base_wheel.y() = nominal_mid_y + (p_base_wheel.y() - nominal_mid_y) * errors.wheel_separation_scale;
    p_base_wheel.z() += wheel_radius_m_[i] - wheel.radius_m;

    shapes_.push_back(std::make_unique<btSphereShape>(wheel_radius_m_[i]));
    Eigen::Isometry3d X_base_wheel = Eigen::Isometry3d::Identity();
    X_base_wheel.translation() = p_base_wheel;
    btRigidBody::btRigidBodyConstructionInfo info(
        wheel.mass_kg, nullptr, shapes_.back().get(),
        btVector3(wheel.radial_inertia_kgm2, wheel.axial_inertia_kgm2, wheel.radial_inertia_kgm2));
    info.m_startWorldTransform = to_bt(X_map_base0 * X_base_wheel);
    info.m_friction = 1.0;  // the surface's coefficient applies as it is
    info.m_restitution = 0.0;
    wheels_[i] = std::make_unique<btRigidBody>(info);
    wheels_[i]->setActivationState(DISABLE_DEACTIVATION);
    wheels_[i]->setFlags(0);  // no gyroscopic term, as for the chassis
    physics_.dynamics().addRigidBody(wheels_[i].get(), kWheelGroup, kFloorGroup);

    // Bullet's hinge motor and hinge angle turn B relative to A in the negative
    // sense about the axis given, so the hinge gets the reversed axle axis:
    // then a positive motor speed and a growing angle both mean forward.
    const Eigen::Vector3d pivot_in_chassis = X_body_base * p_base_wheel;
    const Eigen::Vector3d hinge_axis_in_chassis = X_body_base.linear() * -wheel.axis_base;
    const Eigen::Vector3d hinge_axis_in_wheel = -wheel.axis_base;
    hinges_[i] = std::make_unique<btHingeConstraint>(
        *chassis_, *wheels_[i], btVector3(pivot_in_chassis.x(), pivot_in_chassis.y(), pivot_in_chassis.z()),
        btVector3(0, 0, 0),
        btVector3(hinge_axis_in_chassis.x(), hinge_axis_in_chassis.y(), hinge_axis_in_chassis.z()),
        btVector3(hinge_axis_in_wheel.x(), hinge_axis_in_wheel.y(), hinge_axis_in_wheel.z()));
    physics_.dynamics().addConstraint(hinges_[i].get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    last_hinge_angle_rad_[i] = hinges_[i]->getHingeAngle();
  }
  set_wheel_speed_targets(0.0, 0.0);
}

RobotBody::~RobotBody() {
  for (auto& hinge : hinges_) physics_.dynamics().removeConstraint(hinge.get());
  for (auto& wheel : wheels_) physics_.dynamics().removeRigidBody(wheel.get());
  physics_.dynamics().removeRigidBody(chassis_.get());
}

void RobotBody::set_wheel_speed_targets(double left_rad_s, double right_rad_s, int ramp_steps) {
  const double limit = robot_.drive.max_wheel_speed_rad_s;
  const double targets[2] = {std::clamp(left_rad_s, -limit, limit), std::clamp(right_rad_s, -limit, limit)};
  ramp_steps_left_ = std::max(1, ramp_steps);
  for (int i = 0; i < 2; ++i) {
    motor_ramp_rad_s_[i] = (targets[i] - motor_setpoint_rad_s_[i]) / ramp_steps_left_;
  }
  advance_ramp();
}

void RobotBody::advance_ramp() {
  if (ramp_steps_left_ == 0) return;
  --ramp_steps_left_;
  const double max_impulse = robot_.drive.max_wheel_torque_nm * physics_.step_s();
  for (int i = 0; i < 2; ++i) {
    motor_setpoint_rad_s_[i] += motor_ramp_rad_s_[i];
    hinges_[i]->enableAngularMotor(true, motor_setpoint_rad_s_[i], max_impulse);
  }
}

void RobotBody::after_step() {
  for (int i = 0; i < 2; ++i) {
    const double angle = hinges_[i]->getHingeAngle();
    // A wheel turns far less than π per step, so the wrapped difference is the increment.
    wheel_angle_rad_[i] += wrap_angle(angle - last_hinge_angle_rad_[i]);
    last_hinge_angle_rad_[i] = angle;
  }
  advance_ramp();
}

Eigen::Isometry3d RobotBody::X_map_base_3d() const {
  return from_bt(chassis_->getCenterOfMassTransform()) * X_base_body_.inverse();
}

Pose2 RobotBody::X_map_base() const {
  return planar(X_map_base_3d());
}

void RobotBody::teleport(const Pose2& X_map_base) {
  const Eigen::Isometry3d X_old = X_map_base_3d();
  Eigen::Isometry3d X_new = Eigen::Isometry3d::Identity();
  X_new.translation() = Eigen::Vector3d(X_map_base.x_m, X_map_base.y_m, X_old.translation().z());
  X_new.linear() = Eigen::AngleAxisd(X_map_base.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const btTransform move = to_bt(X_new * X_old.inverse());
  for (btRigidBody* body : {chassis_.get(), wheels_[0].get(), wheels_[1].get()}) {
    const btTransform moved = move * body->getCenterOfMassTransform();
    body->setCenterOfMassTransform(moved);
    body->setInterpolationWorldTransform(moved);
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
    body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
    body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
    body->activate(true);
  }
}

bool RobotBody::upright() const { return X_map_base_3d().linear()(2, 2) > std::cos(M_PI / 4.0); }

}  // namespace driftlab
