// SPDX-License-Identifier: Apache-2.0
// A differential-drive robot as described by its URDF (robots/*.urdf): the
// rigid chassis (base_link and every link fixed to it), the two driven wheels,
// the sonar frames, and the drive-train parameters of the <driftlab> extension
// element. Constant during a run; the simulator builds Bullet bodies from it.
//
// The extension element, ignored by other URDF tools (urdfdom drops unknown
// elements), sits directly under <robot>:
//   <driftlab>
//     <drive left_wheel_joint="..." right_wheel_joint="..."
//            encoder_ticks_per_motor_rev="2000" gear_ratio="38.3"
//            max_wheel_torque_nm="3.0" max_wheel_speed_rad_s="12.3"/>
//     <sonar link="sonar_0"/> ...   (firing order = index order)
//     <laser link="laser" beams="181" fov_rad="3.14159265" rate_hz="10"
//            range_min_m="0.02" range_max_m="8"/>   (at most one; optional)
//   </driftlab>
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimators/diff_drive_geometry.h"

namespace driftlab {

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double length_m = 0.0;                                    // cylinder, along its local z
  Eigen::Isometry3d X_base_shape = Eigen::Isometry3d::Identity();
};

// Mass properties about the centre of mass, expressed in base_link axes.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d p_base_com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();
};

struct WheelDescription {
  std::string joint_name;
  std::string link_name;
  Eigen::Vector3d p_base_wheel_m = Eigen::Vector3d::Zero();  // wheel centre on the axle
  Eigen::Vector3d axis_base = Eigen::Vector3d::UnitY();      // positive rotation drives forward
  double radius_m = 0.0;
  double width_m = 0.0;
  double mass_kg = 0.0;
  double axial_inertia_kgm2 = 0.0;   // about the axle
  double radial_inertia_kgm2 = 0.0;  // about a diameter
};

struct SonarMount {
  std::string link_name;
  Eigen::Isometry3d X_base_sonar = Eigen::Isometry3d::Identity();  // beam along the frame's x
};

// A planar laser scanner: its beams lie in the x-y plane of its frame
// (which must be level), counter-clockwise about its z from −fov/2 to
// +fov/2, `beams` of them evenly spaced (the first and last at the ends).
struct LaserMount {
  static constexpr int kMostBeams = 4096;
  std::string link_name;
  Eigen::Isometry3d X_base_laser = Eigen::Isometry3d::Identity();
  int beams = 181;
  double fov_rad = 3.141592653589793;
  double rate_hz = 10.0;
  double range_min_m = 0.0;
  double range_max_m = 8.0;
};

struct DriveParameters {
  double encoder_ticks_per_motor_rev = 0.0;
  double gear_ratio = 0.0;
  double max_wheel_torque_nm = 0.0;
  double max_wheel_speed_rad_s = 0.0;
  double ticks_per_wheel_rev() const { return encoder_ticks_per_motor_rev * gear_ratio; }
};

struct RobotDescription {
  std::string name;
  std::string source_file;
  std::vector<CollisionShape> chassis_shapes;  // base_link and links fixed to it
  MassProperties chassis_mass;
  WheelDescription left_wheel;
  WheelDescription right_wheel;
  std::vector<SonarMount> sonars;
  std::optional<LaserMount> laser;
  DriveParameters drive;

  // The geometry an estimator assumes: the URDF's, without any simulated error.
  DiffDriveGeometry nominal_geometry() const;
  // The chassis outline in base_link, counter-clockwise from front left: the
  // x-y extent of its collision boxes, widened to the wheels' outer faces.
  std::vector<Eigen::Vector2d> footprint_base() const;
};

// Loads and validates a URDF; throws ConfigError naming file, line, column and field.
RobotDescription load_robot(const std::string& path);

}  // namespace driftlab
