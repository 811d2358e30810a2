// SPDX-License-Identifier: Apache-2.0
// The physics a differential-drive test bed rests on: a parked robot stays put, a cruising robot's
// chassis travels what its wheels roll, and slip comes from friction.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "sim/physics/physics_world.h"
#include "sim/physics/robot_body.h"
#include "sim/model/robot_description.h"
#include "sim/model/world_description.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;

// An open floor of one surface, plus a low-friction region far away at x > 50 m.
WorldDescription open_floor(double friction) {
  WorldDescription world;
  world.name = "open_floor";
  world.surfaces = {{"floor", friction}, {"waxed", 0.1}};
  world.floor_regions.push_back({1, {50.0, -10.0}, {80.0, 10.0}});
  return world;
}

class PhysicsTest : public ::testing::Test {
 protected:
  const RobotDescription robot_ = load_robot(source_path("robots/pioneer3dx.urdf"));
  const double radius_m_ = robot_.left_wheel.radius_m;
};

void step_for(PhysicsWorld& physics, RobotBody& robot, double seconds) {
  const auto steps = std::llround(seconds / physics.step_s());
  for (long long i = 0; i < steps; ++i) {
    physics.step();
    robot.after_step();
  }
}

// Accelerates both wheels together at 0.5 m/s² to `speed` (forward).
void ramp_to(PhysicsWorld& physics, RobotBody& robot, double speed, double radius) {
  const auto steps = std::llround(speed / 0.5 / physics.step_s());
  for (long long i = 1; i <= steps; ++i) {
    const double v = speed * static_cast<double>(i) / static_cast<double>(steps);
    robot.set_wheel_speed_targets(v / radius, v / radius);
    physics.step();
    robot.after_step();
  }
}

double rolled_m(const RobotBody& robot) {
  return 0.5 * (robot.left_wheel_angle_rad() * robot.left_wheel_radius_m() +
                robot.right_wheel_angle_rad() * robot.right_wheel_radius_m());
}

TEST_F(PhysicsTest, ParkedRobotCreepsLessThanAMillimetreAndATenthOfADegreeInAMinute) {
  PhysicsWorld physics(open_floor(0.9), PhysicsSettings{});
  RobotBody robot(physics, robot_, {1.0, 2.0, 0.3});
  const Pose2 start = robot.X_map_base();
  step_for(physics, robot, 60.0);
  const Pose2 end = robot.X_map_base();
  const double creep_m = start.distance_to(end);
  const double creep_deg = std::abs(wrap_angle(end.theta_rad - start.theta_rad)) * 180.0 / M_PI;
  std::cout << "[ figure ] creep at rest over 60 s: " << creep_m * 1000.0 << " mm, " << creep_deg << " deg\n";
  RecordProperty("creep_mm", std::to_string(creep_m * 1000.0));
  EXPECT_LT(creep_m, 0.001);
  EXPECT_LT(creep_deg, 0.1);
}

TEST_F(PhysicsTest, CruisingAtHalfAMetrePerSecondTheChassisTravelsWhatTheWheelsRoll) {
  // The lowest friction the requirement allows.
  PhysicsWorld physics(open_floor(0.8), PhysicsSettings{});
  RobotBody robot(physics, robot_, {0.0, 0.0, 0.0});
  ramp_to(physics, robot, 0.5, radius_m_);
  const Pose2 start = robot.X_map_base();
  const double rolled_start = rolled_m(robot);
  step_for(physics, robot, 10.0);
  const Pose2 end = robot.X_map_base();
  const double travel_m = end.x_m - start.x_m;  // forward is +x
  const double rolled = rolled_m(robot) - rolled_start;
  const double disagreement = std::abs(travel_m / rolled - 1.0);
  std::cout << "[ figure ] cruise 0.5 m/s, friction 0.8: chassis " << travel_m << " m, wheels rolled " << rolled
            << " m, disagreement " << disagreement * 100.0 << " %\n";
  EXPECT_NEAR(rolled, 5.0, 0.05);
  EXPECT_LT(disagreement, 0.005);
  EXPECT_NEAR(end.y_m, 0.0, 0.005);  // and it drives straight
}

TEST_F(PhysicsTest, TurningInPlaceTheHeadingFollowsTheWheels) {
  // The wheel contacts lie on the tyre centre lines, so a spin in place turns
  // the chassis by (Δr − Δl)/d: no scrub at rim edges.
  PhysicsWorld physics(open_floor(0.9), PhysicsSettings{});
  RobotBody robot(physics, robot_, {0.0, 0.0, 0.0});
  const double separation = robot_.nominal_geometry().wheel_separation_m;
  double true_turn = 0.0, last_heading = 0.0;
  for (int i = 1; i <= 2000; ++i) {  // 10 s; wheel speeds ramp to ±2 rad/s over the first second
    const double wheel_speed = 2.0 * std::min(1.0, i / 200.0);
    robot.set_wheel_speed_targets(-wheel_speed, wheel_speed);
    physics.step();
    robot.after_step();
    true_turn += wrap_angle(robot.X_map_base().theta_rad - last_heading);
    last_heading = robot.X_map_base().theta_rad;
  }
  const double wheel_turn =
      (robot.right_wheel_angle_rad() - robot.left_wheel_angle_rad()) * radius_m_ / separation;
  std::cout << "[ figure ] spin in place: wheels say " << wheel_turn << " rad, chassis turned " << true_turn
            << " rad (" << 100.0 * (true_turn / wheel_turn - 1.0) << " %), centre moved "
            << robot.X_map_base().distance_to({0, 0, 0}) * 1000.0 << " mm\n";
  EXPECT_GT(wheel_turn, 10.0);
  EXPECT_NEAR(true_turn / wheel_turn, 1.0, 0.002);
  EXPECT_LT(robot.X_map_base().distance_to({0, 0, 0}), 0.005);
}

// Slip of a full-torque start: 1 − chassis travel / wheel roll over the first second.
double full_torque_start_slip(const RobotDescription& robot_description, const WorldDescription& world,
                              const Pose2& start) {
  PhysicsWorld physics(world, PhysicsSettings{});
  RobotBody robot(physics, robot_description, start);
  const double top = robot_description.drive.max_wheel_speed_rad_s;
  robot.set_wheel_speed_targets(top, top);
  step_for(physics, robot, 1.0);
  const double travel_m = robot.X_map_base().distance_to(start);
  return 1.0 - travel_m / rolled_m(robot);
}

TEST_F(PhysicsTest, FullTorqueStartSlipsMoreOnALowFrictionSurfaceThanOnTile) {
  const double tile = full_torque_start_slip(robot_, open_floor(0.9), {0, 0, 0});
  const double waxed = full_torque_start_slip(robot_, open_floor(0.1), {0, 0, 0});
  std::cout << "[ figure ] full-torque start slip over 1 s: tile (0.9) " << tile * 100.0 << " %, low friction (0.1) "
            << waxed * 100.0 << " %\n";
  // At 3 N·m a wheel pushes 31 N, a little more than tile's 0.9 × 32 N of
  // load per wheel allows, so even tile slips a few percent; low friction
  // lets the wheels spin.
  EXPECT_GT(tile, 0.0);
  EXPECT_GT(waxed, 3.0 * tile);
  EXPECT_GT(waxed - tile, 0.2);
}

TEST_F(PhysicsTest, FloorRegionsSetTheFrictionUnderTheWheels) {
  // The same start on the world's low-friction region (x > 50 m) slips as on a
  // low-friction floor: friction is looked up where the wheels touch.
  const double on_region = full_torque_start_slip(robot_, open_floor(0.9), {60.0, 0.0, 0.0});
  const double on_floor = full_torque_start_slip(robot_, open_floor(0.1), {0.0, 0.0, 0.0});
  EXPECT_NEAR(on_region, on_floor, 1e-9);
}

TEST_F(PhysicsTest, WornTyresRollLessGroundPerWheelTurn) {
  // A right tyre 2% small: the robot curves right while the wheels turn alike.
  PhysicsWorld physics(open_floor(0.9), PhysicsSettings{});
  RobotBuildErrors errors;
  errors.right_wheel_radius_scale = 0.98;
  RobotBody robot(physics, robot_, {0, 0, 0}, errors);
  ramp_to(physics, robot, 0.3, radius_m_);
  step_for(physics, robot, 5.0);
  EXPECT_NEAR(robot.right_wheel_radius_m(), 0.98 * radius_m_, 1e-15);
  EXPECT_NEAR(robot.left_wheel_angle_rad(), robot.right_wheel_angle_rad(), 1e-3);
  // Heading change ≈ (r_right − r_left)·φ / d.
  const double expected = (robot.right_wheel_radius_m() - robot.left_wheel_radius_m()) *
                          robot.left_wheel_angle_rad() / robot_.nominal_geometry().wheel_separation_m;
  EXPECT_NEAR(robot.X_map_base().theta_rad, expected, 0.05 * std::abs(expected));
}

}  // namespace
}  // namespace driftlab
