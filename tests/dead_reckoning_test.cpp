// SPDX-License-Identifier: Apache-2.0
#include "estimators/dead_reckoning.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

namespace driftlab {
namespace {

// 1000 ticks per wheel revolution on a wheel of circumference 1 m: 1 mm a tick.
DiffDriveGeometry millimetre_ticks() {
  DiffDriveGeometry g;
  g.wheel_radius_m = 0.5 / M_PI;
  g.wheel_separation_m = 0.5;
  g.ticks_per_wheel_rev = 1000.0;
  return g;
}

DeadReckoning run(const std::vector<std::pair<std::int64_t, std::int64_t>>& increments,
                  OdometryIntegration integration = OdometryIntegration::kStraightThenTurn,
                  Pose2 start = {}) {
  DeadReckoning dr("dr", millimetre_ticks(), start, integration);
  std::int64_t left = 0, right = 0;
  double t = 0.0;
  dr.on_encoder({t, left, right});
  for (const auto& [dl, dr_ticks] : increments) {
    left += dl;
    right += dr_ticks;
    t += 0.01;
    dr.on_encoder({t, left, right});
  }
  return dr;
}

TEST(DiffDriveGeometry, TickIsCircumferenceOverTicksPerRevolution) {
  EXPECT_NEAR(millimetre_ticks().metres_per_tick(), 0.001, 1e-18);
  EXPECT_NEAR(millimetre_ticks().ticks_to_metres(-2500), -2.5, 1e-15);
  DiffDriveGeometry bad = millimetre_ticks();
  bad.wheel_separation_m = 0.0;
  EXPECT_NE(bad.validate().find("wheel_separation_m"), std::string::npos);
  EXPECT_EQ(millimetre_ticks().validate(), "");
}

TEST(DeadReckoning, FirstReadingOnlySetsTheTickReference) {
  DeadReckoning dr("dr", millimetre_ticks(), {1.0, 2.0, 0.5});
  dr.on_encoder({0.0, 123456, -98765});
  EXPECT_EQ(dr.pose_map_base().x_m, 1.0);
  EXPECT_EQ(dr.pose_map_base().y_m, 2.0);
  EXPECT_EQ(dr.pose_map_base().theta_rad, 0.5);
}

TEST(DeadReckoning, EqualIncrementsDriveStraightByTheirMean) {
  // Eq 1.1: Δθ = 0, Δs = (Δr + Δl)/2 = 1 mm per step.
  const DeadReckoning dr = run(std::vector<std::pair<std::int64_t, std::int64_t>>(2000, {1, 1}),
                               OdometryIntegration::kStraightThenTurn, {0.0, 0.0, M_PI / 6.0});
  EXPECT_NEAR(dr.pose_map_base().x_m, 2.0 * std::cos(M_PI / 6.0), 1e-12);
  EXPECT_NEAR(dr.pose_map_base().y_m, 2.0 * std::sin(M_PI / 6.0), 1e-12);
  EXPECT_DOUBLE_EQ(dr.pose_map_base().theta_rad, M_PI / 6.0);
  EXPECT_NEAR(dr.travelled_m(), 2.0, 1e-12);
}

TEST(DeadReckoning, OppositeIncrementsTurnInPlaceByTheirDifferenceOverTheAxle) {
  // Δr − Δl = 2 mm per step over d = 0.5 m: 0.004 rad per step, Δs = 0.
  const DeadReckoning dr = run(std::vector<std::pair<std::int64_t, std::int64_t>>(100, {-1, 1}));
  EXPECT_EQ(dr.pose_map_base().x_m, 0.0);
  EXPECT_EQ(dr.pose_map_base().y_m, 0.0);
  EXPECT_NEAR(dr.pose_map_base().theta_rad, 0.4, 1e-14);
  EXPECT_NEAR(dr.turned_rad(), 0.4, 1e-14);
}

TEST(DeadReckoning, ArcIntegrationFollowsAConstantCurvatureCircleExactly) {
  // Left 1 mm, right 3 mm per step: Δs = 2 mm, Δθ = 2 mm/0.5 m = 0.004 rad,
  // radius Δs/Δθ = 0.5 m. After about a quarter circle the robot is near (R, R).
  const int steps = static_cast<int>(std::round((M_PI / 2.0) / 0.004));
  const double turned = steps * 0.004;
  const double radius = 0.5;
  const DeadReckoning dr =
      run(std::vector<std::pair<std::int64_t, std::int64_t>>(steps, {1, 3}), OdometryIntegration::kArc);
  EXPECT_NEAR(dr.pose_map_base().x_m, radius * std::sin(turned), 1e-12);
  EXPECT_NEAR(dr.pose_map_base().y_m, radius * (1.0 - std::cos(turned)), 1e-12);
  EXPECT_NEAR(dr.pose_map_base().theta_rad, turned, 1e-12);
}

TEST(DeadReckoning, StraightThenTurnStepsSumToAPolygonLaggingTheArcByHalfAStep) {
  // The notes' steps move Δs along headings 0, Δθ, 2Δθ, ...: the end point is
  // the geometric sum Δs·(e^{iNΔθ} − 1)/(e^{iΔθ} − 1). Against the exact arc
  // (Δs/Δθ)·(e^{iNΔθ} − 1)/i that is the chord rotated back by Δθ/2 (and
  // stretched by (Δθ/2)/sin(Δθ/2)), so the two ends lie chord·Δθ/2 apart.
  const int steps = 196;
  const double ds = 0.002, dtheta = 0.004;
  const DeadReckoning dr = run(std::vector<std::pair<std::int64_t, std::int64_t>>(steps, {1, 3}));
  const std::complex<double> unit(std::cos(dtheta), std::sin(dtheta));
  const std::complex<double> end = ds * (std::pow(unit, steps) - 1.0) / (unit - 1.0);
  EXPECT_NEAR(dr.pose_map_base().x_m, end.real(), 1e-12);
  EXPECT_NEAR(dr.pose_map_base().y_m, end.imag(), 1e-12);
  const DeadReckoning arc =
      run(std::vector<std::pair<std::int64_t, std::int64_t>>(steps, {1, 3}), OdometryIntegration::kArc);
  const double chord = std::hypot(arc.pose_map_base().x_m, arc.pose_map_base().y_m);
  const double lag = arc.pose_map_base().distance_to(dr.pose_map_base());
  EXPECT_NEAR(lag, chord * dtheta / 2.0, chord * dtheta / 2.0 * 1e-3);
}

TEST(DeadReckoning, TickQuantizationBoundsTheRecoveredDistance) {
  // A wheel that rolled 0.9999 m reports 999 whole ticks: odometry says
  // 0.999 m, short by less than one tick.
  DiffDriveGeometry g = millimetre_ticks();
  DeadReckoning dr("dr", g, {});
  dr.on_encoder({0.0, 0, 0});
  const auto ticks = static_cast<std::int64_t>(std::floor(0.9999 / g.metres_per_tick()));
  dr.on_encoder({1.0, ticks, ticks});
  EXPECT_EQ(ticks, 999);
  EXPECT_NEAR(dr.pose_map_base().x_m, 0.999, 1e-15);
  EXPECT_LT(0.9999 - dr.pose_map_base().x_m, g.metres_per_tick());
}

}  // namespace
}  // namespace driftlab
