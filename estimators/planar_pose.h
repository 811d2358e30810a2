// SPDX-License-Identifier: Apache-2.0
// A 3-D transform seen from above: its translation's x and y and the heading
// of its x axis in the plane, atan2(R₁₀, R₀₀) (the yaw of its Z-Y-X Euler
// angles). Mounts, bodies and frames are planar this way wherever a 2-D
// estimator or a 2-D picture meets the 3-D world.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "estimators/pose2.h"

namespace driftlab {

inline Pose2 planar(const Eigen::Isometry3d& X) {
  return {X.translation().x(), X.translation().y(), std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
}

// The yaw alone.
inline double planar_heading(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

}  // namespace driftlab
