// SPDX-License-Identifier: Apache-2.0
// The simulated sonar against the map and against the sonar model.
#include "sim/physics/sonar_ring.h"

#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/planar_pose.h"
#include "estimators/statistics.h"
#include "sim/physics/robot_body.h"
#include "sim/model/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;

// What the same cone sees in the estimators' 2-D map.
BeamEcho map_cone(const MapRayCaster& caster, const RobotDescription& robot, int transducer, const Pose2& X_map_base,
                  const SonarSettings& settings) {
  const Eigen::Isometry3d& X_base_sonar = robot.sonars[transducer].X_base_sonar;
  const Pose2 X_base_sonar_2d = planar(X_base_sonar);
  const Pose2 X_map_sonar = X_map_base.compose(X_base_sonar_2d);
  std::vector<RayHit> hits;
  for (const double offset : cone_ray_offsets(settings.cone_half_angle_rad, settings.rays_per_cone)) {
    hits.push_back(caster.cast({X_map_sonar.x_m, X_map_sonar.y_m}, X_map_sonar.theta_rad + offset,
                               settings.model.max_range_m));
  }
  return cone_echo(hits, settings.model.reflection_limit_rad);
}

Eigen::Isometry3d planar(const Pose2& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
  return X;
}

TEST(SonarRing, BulletAndTheMapSeeTheSameConeForEveryTransducer) {
  const WorldDescription world = load_world(source_path("worlds/office.yaml"));
  const RobotDescription robot = load_robot(source_path("robots/pioneer3dx.urdf"));
  PhysicsWorld physics(world, PhysicsSettings{});
  const SonarSettings settings;
  SonarRing ring(physics, robot, settings, RandomStream(1, "sonar"));
  const MapRayCaster caster(build_map(world));
  int surfaces = 0;
  for (const Pose2& pose : {Pose2{-8.0, 0.0, 0.0}, Pose2{-2.5, 2.5, 1.2}, Pose2{6.0, 6.0, -2.0}}) {
    for (int i = 0; i < ring.transducer_count(); ++i) {
      const BeamEcho bullet = ring.cone(i, planar(pose));
      const BeamEcho map = map_cone(caster, robot, i, pose, settings);
      ASSERT_EQ(bullet.surface, map.surface) << "transducer " << i;
      if (!bullet.surface) continue;
      ++surfaces;
      EXPECT_NEAR(bullet.distance_m, map.distance_m, 1e-6) << "transducer " << i;
      EXPECT_NEAR(bullet.incidence_rad, map.incidence_rad, 1e-6) << "transducer " << i;
    }
  }
  EXPECT_GT(surfaces, 30);
}

TEST(SonarRing, ReadingsFollowTheSonarModel) {
  // A wall ahead of sonar 3 (heading 10°): 2 m away straight across it,
  // turned 8° and turned 40°; 3.5 m away turned 12°; 1 m away turned 20°;
  // and 0.1 m away, inside the 15 cm minimum range. 20,000 readings each,
  // binned in 25 cm plus the max-range reading, against the model's bin
  // masses at the cone's (d, φ): Pearson's χ² below its critical value at
  // 1% for the six together (Bonferroni: 1/6 % each).
  const RobotDescription robot = load_robot(source_path("robots/pioneer3dx.urdf"));
  const SonarSettings settings;
  const Eigen::Isometry3d& X_base_sonar = robot.sonars[3].X_base_sonar;
  const double sonar_heading = planar_heading(X_base_sonar);
  const std::vector<std::pair<double, double>> walls = {{2.0, 0.0}, {2.0, 8.0},  {2.0, 40.0},
                                                        {3.5, 12.0}, {1.0, 20.0}, {0.1, 0.0}};
  const double each_level = 0.01 / static_cast<double>(walls.size());
  for (const auto& [wall_distance_m, wall_turn_deg] : walls) {
    WorldDescription world;
    world.name = "wall";
    world.surfaces = {{"tile", 0.9}};
    const Eigen::Vector2d sonar(X_base_sonar.translation().x(), X_base_sonar.translation().y());
    const Eigen::Vector2d ahead =
        sonar + wall_distance_m * Eigen::Vector2d(std::cos(sonar_heading), std::sin(sonar_heading));
    const double wall_direction = sonar_heading + M_PI / 2.0 + wall_turn_deg * M_PI / 180.0;
    const Eigen::Vector2d along(std::cos(wall_direction), std::sin(wall_direction));
    world.walls.push_back({{ahead.x() - 3.0 * along.x(), ahead.y() - 3.0 * along.y()},
                           {ahead.x() + 3.0 * along.x(), ahead.y() + 3.0 * along.y()}, 0.1, 0.6});
    PhysicsWorld physics(world, PhysicsSettings{});
    SonarRing ring(physics, robot, settings, RandomStream(5, "sonar_histogram"));
    const Eigen::Isometry3d X_map_base = Eigen::Isometry3d::Identity();
    const BeamEcho echo = ring.cone(3, X_map_base);
    ASSERT_TRUE(echo.surface);
    const double m = settings.model.max_range_m;
    const int n = 20000, bins = 20;
    std::vector<double> counts(bins + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const SonarReading r = ring.fire_transducer(3, 0.0, X_map_base);
      counts[r.max_range ? bins : std::min(bins - 1, static_cast<int>(r.range_m / (m / bins)))] += 1.0;
    }
    const SonarModel& model = ring.model();
    std::vector<double> expected(bins + 1, 0.0);
    for (int b = 0; b < bins; ++b) {
      const double lo = b * m / bins, hi = (b + 1) * m / bins;
      const int steps = 4000;
      double mass = 0.0;
      for (int k = 0; k < steps; ++k) mass += model.density(lo + (k + 0.5) * (hi - lo) / steps, echo.distance_m, echo.incidence_rad);
      expected[b] = n * mass * (hi - lo) / steps;
    }
    expected[bins] = n * model.max_range_mass(echo.distance_m, echo.incidence_rad);
    const auto [chi2, dof] = driftlab::testing::pearson_chi_square(counts, expected);
    const int cells = dof + 1;
    const double critical = chi_square_quantile(1.0 - each_level, dof);
    std::cout << "[ figure ] simulated sonar, wall " << wall_distance_m << " m away turned " << wall_turn_deg
              << " deg: cone d " << echo.distance_m
              << " m, phi " << echo.incidence_rad * 180.0 / M_PI << " deg, chi2 " << chi2 << " over " << cells - 1
              << " dof (critical " << critical << " at 1/6 %)\n";
    EXPECT_LT(chi2, critical);
  }
}

}  // namespace
}  // namespace driftlab
