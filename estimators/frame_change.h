// SPDX-License-Identifier: Apache-2.0
// Changes of viewpoint between the robot's frame and other poses' frames
// (§6.1.4). With X_a_b the pose of b in frame a:
//   Eq 6.21  ᴿp = R(θr)·(ᴳp − r):  X_robot_p = X_map_robot⁻¹ ∘ X_map_p
//   Eq 6.22  ᴳp = R(−θr)·ᴿp + r:   X_map_p   = X_map_robot ∘ X_robot_p
// and the notes' sfChangeVP / sfUnchangeVP, which take a point between the
// robot's frame and the frame of another pose a that is itself given in the
// robot's frame.
#pragma once

#include "estimators/pose2.h"

namespace driftlab {

// Eq 6.21: a map-frame pose seen from the robot.
Pose2 map_to_robot(const Pose2& X_map_robot, const Pose2& X_map_p);
// Eq 6.22: a robot-frame pose placed in the map.
Pose2 robot_to_map(const Pose2& X_map_robot, const Pose2& X_robot_p);
// sfChangeVP: ᴿb → ᵃb, with a given in the robot frame.
Pose2 robot_to_frame(const Pose2& X_robot_a, const Pose2& X_robot_b);
// sfUnchangeVP: ᵃb → ᴿb, with a given in the robot frame.
Pose2 frame_to_robot(const Pose2& X_robot_a, const Pose2& X_a_b);

}  // namespace driftlab
