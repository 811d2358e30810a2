// SPDX-License-Identifier: Apache-2.0
#include "estimators/frame_change.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimators/gaussian_pose.h"

namespace driftlab {
namespace {

void expect_pose_near(const Pose2& a, const Pose2& b, double tolerance = 1e-12) {
  EXPECT_NEAR(a.x_m, b.x_m, tolerance);
  EXPECT_NEAR(a.y_m, b.y_m, tolerance);
  EXPECT_NEAR(wrap_angle(a.theta_rad - b.theta_rad), 0.0, tolerance);
}

TEST(FrameChange, MapToRobotIsEq621) {
  // ᴿp = R(θr)·(ᴳp − r), with R of Eq 4.5.
  const Pose2 X_map_robot{2.0, -1.0, 0.8};
  const Pose2 X_map_p{-0.5, 3.0, -2.0};
  const Eigen::Vector3d expected =
      frame_rotation(X_map_robot.theta_rad) *
      Eigen::Vector3d(X_map_p.x_m - X_map_robot.x_m, X_map_p.y_m - X_map_robot.y_m,
                      X_map_p.theta_rad - X_map_robot.theta_rad);
  const Pose2 X_robot_p = map_to_robot(X_map_robot, X_map_p);
  expect_pose_near(X_robot_p, {expected.x(), expected.y(), expected.z()});
  // Eq 6.22 takes it back.
  expect_pose_near(robot_to_map(X_map_robot, X_robot_p), X_map_p);
}

TEST(FrameChange, APointOneMetreInFrontOfAPersonIsFoundInTheRobotFrame) {
  // §6.1.4's example: a person 3 m ahead and 1 m left of the robot, facing
  // back towards it (heading π); 1 m in front of the person, in the person's
  // frame, is (1, 0, 0): in the robot's frame that is 2 m ahead, 1 m left.
  const Pose2 X_robot_person{3.0, 1.0, M_PI};
  const Pose2 X_person_goal{1.0, 0.0, 0.0};
  const Pose2 X_robot_goal = frame_to_robot(X_robot_person, X_person_goal);
  expect_pose_near(X_robot_goal, {2.0, 1.0, M_PI});
  // sfChangeVP undoes sfUnchangeVP.
  expect_pose_near(robot_to_frame(X_robot_person, X_robot_goal), X_person_goal);
}

TEST(FrameChange, CompositionIsAssociativeAndRoundTripsAcrossPi) {
  const Pose2 a{1.0, 2.0, 3.0}, b{-0.5, 0.25, 2.5}, c{0.3, -1.2, -3.1};
  expect_pose_near(a.compose(b).compose(c), a.compose(b.compose(c)));
  for (double theta = -3.0 * M_PI; theta < 3.0 * M_PI; theta += 0.37) {
    const Pose2 X_map_robot{0.4, -0.7, theta};
    const Pose2 X_map_p{1.0, 1.0, wrap_angle(theta + 3.0)};
    const Pose2 back = robot_to_map(X_map_robot, map_to_robot(X_map_robot, X_map_p));
    expect_pose_near(back, X_map_p);
    EXPECT_GT(back.theta_rad, -M_PI);
    EXPECT_LE(back.theta_rad, M_PI);
  }
}

}  // namespace
}  // namespace driftlab
