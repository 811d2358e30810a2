// SPDX-License-Identifier: Apache-2.0
#include "estimators/frame_change.h"

namespace driftlab {

Pose2 map_to_robot(const Pose2& X_map_robot, const Pose2& X_map_p) { return X_map_robot.between(X_map_p); }
Pose2 robot_to_map(const Pose2& X_map_robot, const Pose2& X_robot_p) { return X_map_robot.compose(X_robot_p); }
Pose2 robot_to_frame(const Pose2& X_robot_a, const Pose2& X_robot_b) { return X_robot_a.between(X_robot_b); }
Pose2 frame_to_robot(const Pose2& X_robot_a, const Pose2& X_a_b) { return X_robot_a.compose(X_a_b); }

}  // namespace driftlab
