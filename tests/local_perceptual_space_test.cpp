// SPDX-License-Identifier: Apache-2.0
#include "estimators/local_perceptual_space.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

Artifact point(const std::string& name, Pose2 pose) { return {name, ArtifactKind::kPoint, pose, 0.0, 0.0}; }

TEST(Artifact, ExtentsFollowTheKind) {
  Artifact corridor{"c", ArtifactKind::kCorridor, {1.0, 2.0, 0.5}, 2.0, 10.0};
  EXPECT_EQ(corridor.validate(), "");
  const auto headings = corridor.headings_rad();
  EXPECT_DOUBLE_EQ(headings[0], 0.5);
  EXPECT_NEAR(headings[1], 0.5 - M_PI, 1e-15);  // symmetric under a half turn
  Artifact door{"d", ArtifactKind::kDoor, {}, 0.9, 0.0};
  EXPECT_EQ(door.validate(), "");
  EXPECT_EQ(door.headings_rad()[0], door.headings_rad()[1]);
  door.length_m = 1.0;
  EXPECT_NE(door.validate(), "");
  EXPECT_NE(Artifact({"w", ArtifactKind::kWall, {}, 0.0, -1.0}).validate(), "");
  ArtifactKind kind;
  EXPECT_TRUE(parse_artifact_kind("junction", &kind));
  EXPECT_EQ(kind, ArtifactKind::kJunction);
  EXPECT_FALSE(parse_artifact_kind("window", &kind));
}

TEST(LocalPerceptualSpace, SettingEitherCoordinateSetsTheOther) {
  LocalPerceptualSpace lps({1.0, 1.0, M_PI / 2.0});
  lps.add_in_map(point("a", {1.0, 3.0, M_PI / 2.0}));
  const Pose2 local = lps.in_robot_frame("a").pose;  // 2 m straight ahead
  EXPECT_NEAR(local.x_m, 2.0, 1e-15);
  EXPECT_NEAR(local.y_m, 0.0, 1e-15);
  lps.set_pose_in_robot_frame("a", {0.0, 1.0, 0.0});  // 1 m to the robot's left is −x in the map
  EXPECT_NEAR(lps.in_map("a").pose.x_m, 0.0, 1e-15);
  EXPECT_NEAR(lps.in_map("a").pose.y_m, 1.0, 1e-15);
  lps.set_pose_in_map("a", {1.0, 1.5, 0.0});
  EXPECT_NEAR(lps.in_robot_frame("a").pose.x_m, 0.5, 1e-15);
}

TEST(LocalPerceptualSpace, AddingTheSameArtifactTwiceIsRefused) {
  LocalPerceptualSpace lps;
  lps.add_in_map(point("door_3", {2.0, 0.0, 0.0}));
  EXPECT_THROW(lps.add_in_map(point("door_3", {2.0, 0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(lps.add_in_robot_frame(point("door_3", {0.0, 0.0, 0.0})), std::invalid_argument);
  EXPECT_EQ(lps.names().size(), 1u);
  EXPECT_THROW(lps.in_map("door_4"), std::out_of_range);
  EXPECT_THROW(lps.add_in_map({"bad", ArtifactKind::kCorridor, {}, 0.0, 1.0}), std::invalid_argument);
}

TEST(LocalPerceptualSpace, RobotFrameCoordinatesFollowTheRobotsEstimate) {
  LocalPerceptualSpace lps;
  lps.add_in_map(point("wall_corner", {4.0, 0.0, 0.0}));
  lps.set_robot_pose({1.0, 0.0, 0.0});  // drove 1 m
  EXPECT_NEAR(lps.in_robot_frame("wall_corner").pose.x_m, 3.0, 1e-15);
  EXPECT_NEAR(lps.in_map("wall_corner").pose.x_m, 4.0, 1e-15);
}

TEST(LocalPerceptualSpace, MovingTheRobotKeepsWhatItPerceivedAroundIt) {
  // sfMoveRobot: relocalized 1 m further along and turned by 90°. A person
  // seen 2 m ahead stays 2 m ahead; the map's door stays where the map says.
  LocalPerceptualSpace lps({0.0, 0.0, 0.0});
  lps.add_in_robot_frame(point("person", {2.0, 0.0, M_PI}));
  lps.add_in_map(point("door", {5.0, 0.0, 0.0}));
  lps.move_robot({1.0, 0.0, M_PI / 2.0});
  const Pose2 person = lps.in_robot_frame("person").pose;
  EXPECT_NEAR(person.x_m, 2.0, 1e-15);
  EXPECT_NEAR(person.y_m, 0.0, 1e-15);
  EXPECT_NEAR(lps.in_map("person").pose.y_m, 2.0, 1e-15);
  EXPECT_NEAR(lps.in_map("door").pose.x_m, 5.0, 1e-15);
  EXPECT_NEAR(lps.in_robot_frame("door").pose.y_m, -4.0, 1e-15);
}

}  // namespace
}  // namespace driftlab
