// SPDX-License-Identifier: Apache-2.0
#include "sim/model/robot_description.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimators/planar_pose.h"
#include "test_support.h"

namespace driftlab {
namespace {

class Pioneer3dxTest : public ::testing::Test {
 protected:
  const RobotDescription robot_ = load_robot(driftlab::testing::source_path("robots/pioneer3dx.urdf"));
};

TEST_F(Pioneer3dxTest, WheelsAre195MillimetresOnA334MillimetreAxle) {
  const DiffDriveGeometry g = robot_.nominal_geometry();
  EXPECT_DOUBLE_EQ(g.wheel_radius_m, 0.0975);
  EXPECT_DOUBLE_EQ(g.wheel_separation_m, 0.334);
  EXPECT_DOUBLE_EQ(robot_.left_wheel.p_base_wheel_m.z(), 0.0975);
  EXPECT_EQ(robot_.left_wheel.joint_name, "left_wheel_joint");
  EXPECT_EQ(robot_.right_wheel.joint_name, "right_wheel_joint");
  EXPECT_GT(robot_.left_wheel.p_base_wheel_m.y(), 0.0);
}

TEST_F(Pioneer3dxTest, DriveTrainComesFromTheExtensionElement) {
  EXPECT_DOUBLE_EQ(robot_.drive.encoder_ticks_per_motor_rev, 2000.0);
  EXPECT_DOUBLE_EQ(robot_.drive.gear_ratio, 38.3);
  EXPECT_DOUBLE_EQ(robot_.drive.ticks_per_wheel_rev(), 76600.0);
  EXPECT_DOUBLE_EQ(robot_.drive.max_wheel_torque_nm, 3.0);
  EXPECT_DOUBLE_EQ(robot_.drive.max_wheel_speed_rad_s, 12.3);
}

TEST_F(Pioneer3dxTest, MassIsTheChassisPlusFixedLinks) {
  EXPECT_DOUBLE_EQ(robot_.chassis_mass.mass_kg, 8.0);
  EXPECT_NEAR(robot_.chassis_mass.p_base_com_m.x(), -0.06, 1e-12);
  EXPECT_DOUBLE_EQ(robot_.left_wheel.mass_kg + robot_.right_wheel.mass_kg + robot_.chassis_mass.mass_kg, 9.0);
  // Chassis box and caster sphere; sonar links carry no geometry.
  EXPECT_EQ(robot_.chassis_shapes.size(), 2u);
}

TEST_F(Pioneer3dxTest, SonarRingMatchesThePublishedTable) {
  // (x mm, y mm, heading deg), sonar 0 to 15.
  const double table[16][3] = {{69, 136, 90},     {114, 119, 50},    {148, 78, 30},     {166, 27, 10},
                               {166, -27, -10},   {148, -78, -30},   {114, -119, -50},  {69, -136, -90},
                               {-157, -136, -90}, {-203, -119, -130}, {-237, -78, -150}, {-255, -27, -170},
                               {-255, 27, 170},   {-237, 78, 150},   {-203, 119, 130},  {-157, 136, 90}};
  ASSERT_EQ(robot_.sonars.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    const auto& X = robot_.sonars[i].X_base_sonar;
    EXPECT_EQ(robot_.sonars[i].link_name, "sonar_" + std::to_string(i));
    EXPECT_NEAR(X.translation().x(), table[i][0] / 1000.0, 1e-12) << "sonar " << i;
    EXPECT_NEAR(X.translation().y(), table[i][1] / 1000.0, 1e-12) << "sonar " << i;
    const double heading = planar_heading(X);
    EXPECT_NEAR(heading, table[i][2] * M_PI / 180.0, 1e-6) << "sonar " << i;
  }
}

}  // namespace
}  // namespace driftlab
