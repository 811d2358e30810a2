// SPDX-License-Identifier: Apache-2.0
#include "estimators/pose2.h"

#include <cmath>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenIntervalMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.0 * M_PI / 2.0), M_PI / 2.0, 1e-15);
  EXPECT_NEAR(wrap_angle(20.0 * M_PI + 0.1), 0.1, 1e-13);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  const Pose2 X_a_b{1.5, -2.0, 2.5};
  const Pose2 identity = X_a_b.compose(X_a_b.inverse());
  EXPECT_NEAR(identity.x_m, 0.0, 1e-15);
  EXPECT_NEAR(identity.y_m, 0.0, 1e-15);
  EXPECT_NEAR(identity.theta_rad, 0.0, 1e-15);
}

TEST(Pose2, ComposeMovesAlongTheRotatedAxes) {
  // A robot at (1, 2) facing +y; a point 1 m ahead and 0.5 m left of it.
  const Pose2 X_map_base{1.0, 2.0, M_PI / 2.0};
  const Pose2 X_base_point{1.0, 0.5, 0.0};
  const Pose2 X_map_point = X_map_base.compose(X_base_point);
  EXPECT_NEAR(X_map_point.x_m, 0.5, 1e-15);
  EXPECT_NEAR(X_map_point.y_m, 3.0, 1e-15);
  EXPECT_NEAR(X_map_point.theta_rad, M_PI / 2.0, 1e-15);
}

TEST(Pose2, BetweenUndoesCompose) {
  const Pose2 X_map_a{-3.0, 4.0, -2.9};
  const Pose2 X_a_b{0.7, -0.2, 0.5};
  const Pose2 recovered = X_map_a.between(X_map_a.compose(X_a_b));
  EXPECT_NEAR(recovered.x_m, X_a_b.x_m, 1e-14);
  EXPECT_NEAR(recovered.y_m, X_a_b.y_m, 1e-14);
  EXPECT_NEAR(recovered.theta_rad, X_a_b.theta_rad, 1e-14);
}

TEST(Pose2, ComposedHeadingsWrapAcrossPi) {
  const Pose2 X_map_base{0.0, 0.0, 3.0};
  const Pose2 turned = X_map_base.compose({0.0, 0.0, 0.5});
  EXPECT_NEAR(turned.theta_rad, 3.5 - 2.0 * M_PI, 1e-15);
}

}  // namespace
}  // namespace driftlab
