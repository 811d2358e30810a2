// SPDX-License-Identifier: Apache-2.0
// The laser: its beam model (Thrun's four parts) against its own sampler and
// its integral, and the simulated scanner against the map and the model.
#include "sim/physics/laser_scanner.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/laser_beam_model.h"
#include "estimators/map_ray_caster.h"
#include "estimators/statistics.h"
#include "sim/model/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;
constexpr double kNoSurface = std::numeric_limits<double>::infinity();

Eigen::Isometry3d planar(double x, double y, double theta) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, 0.0);
  return X;
}

TEST(LaserBeamModel, DensityAndMaxRangeMassMakeOneAndMassesAreTheDensitysIntegral) {
  const LaserBeamModel model(LaserBeamModelParameters{});
  for (const double z_true : {0.05, 0.5, 3.0, 7.99, 8.0, kNoSurface}) {
    const int steps = 400000;
    const double m = model.parameters().range_max_m, h = m / steps;
    double integral = 0.0, first_metre = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double z = (k + 0.5) * h;
      const double p = model.density(z, z_true);
      ASSERT_GE(p, 0.0);
      integral += p * h;
      if (z < 1.0) first_metre += p * h;
    }
    EXPECT_NEAR(integral + model.max_range_mass(z_true), 1.0, 2e-5) << "z* " << z_true;
    EXPECT_NEAR(model.mass_between(0.0, 1.0, z_true), first_metre, 2e-5) << "z* " << z_true;
    EXPECT_NEAR(model.mass_between(0.0, m, z_true) + model.max_range_mass(z_true), 1.0, 1e-12) << "z* " << z_true;
  }
  // No surface within range: the hit's share is a max-range reading too.
  EXPECT_DOUBLE_EQ(model.max_range_mass(kNoSurface), 0.9 + 0.03);
  EXPECT_DOUBLE_EQ(model.max_range_mass(3.0), 0.03);
  EXPECT_DOUBLE_EQ(model.likelihood(8.0, 3.0), 0.03);
}

TEST(LaserBeamModel, InvalidParametersAreRefusedWithTheField) {
  LaserBeamModelParameters p;
  p.z_hit = 0.95;
  EXPECT_EQ(p.validate(), "z_hit + z_short + z_max + z_rand must be 1, got 1.050000");
  p = {};
  p.sigma_hit_m = 9.0;
  EXPECT_EQ(p.validate(), "sigma_hit_m must be > 0 and at most range_max_m");
  EXPECT_THROW(LaserBeamModel{p}, std::invalid_argument);
}

// Pearson's χ² of `n` readings binned in 20 bins of [0, z_max) and the
// max-range reading, against the model's masses; below the critical value at `level`.
void expect_readings_follow_the_model(const LaserBeamModel& model, double z_true, const std::vector<double>& readings,
                                      double level) {
  const double m = model.parameters().range_max_m;
  const int bins = 40;
  std::vector<double> counts(bins + 1, 0.0), expected(bins + 1, 0.0);
  for (const double z : readings) counts[z >= m ? bins : std::min(bins - 1, static_cast<int>(z / (m / bins)))] += 1.0;
  const double n = static_cast<double>(readings.size());
  for (int b = 0; b < bins; ++b) expected[b] = n * model.mass_between(b * m / bins, (b + 1) * m / bins, z_true);
  expected[bins] = n * model.max_range_mass(z_true);
  const auto [chi2, dof] = driftlab::testing::pearson_chi_square(counts, expected);
  const double critical = chi_square_quantile(1.0 - level, dof);
  std::cout << "[ figure ] laser readings at z* " << z_true << " m: chi2 " << chi2 << " over " << dof << " dof (critical "
            << critical << ")\n";
  EXPECT_LT(chi2, critical) << "z* " << z_true;
}

TEST(LaserBeamModel, ItsSamplerDrawsItsDensity) {
  // Four true ranges, 50,000 draws each; 1% for the four together (Bonferroni).
  LaserBeamModelParameters p;
  p.sigma_hit_m = 0.2;  // wide enough to spread over several bins
  p.z_hit = 0.7, p.z_short = 0.15, p.z_max = 0.05, p.z_rand = 0.1;
  const LaserBeamModel model(p);
  RandomStream random(11, "laser_model");
  for (const double z_true : {0.3, 2.0, 7.9, kNoSurface}) {
    std::vector<double> readings(50000);
    for (double& z : readings) z = model.sample(z_true, random);
    expect_readings_follow_the_model(model, z_true, readings, 0.01 / 4);
  }
}

TEST(LaserScanner, BulletAndTheMapSeeTheSameRangesOnEveryBeam) {
  const WorldDescription world = load_world(source_path("worlds/office.yaml"));
  const RobotDescription robot = load_robot(source_path("robots/pioneer3dx.urdf"));
  ASSERT_TRUE(robot.laser.has_value());
  PhysicsWorld physics(world, PhysicsSettings{});
  LaserSettings settings;
  settings.enabled = true;
  LaserScanner scanner(physics, robot, settings, RandomStream(1, "laser"));
  const LaserGeometry& g = scanner.geometry();
  EXPECT_EQ(g.beams, 181);
  EXPECT_NEAR(g.angle_increment_rad, M_PI / 180.0, 1e-15);
  const MapRayCaster caster(build_map(world));
  int hits = 0;
  for (const Eigen::Isometry3d& X_map_base : {planar(-8.0, 0.0, 0.0), planar(-2.5, 2.5, 1.2), planar(6.0, 6.0, -2.0)}) {
    const std::vector<double> ranges = scanner.true_ranges(X_map_base);
    const Eigen::Isometry3d X_map_laser = X_map_base * robot.laser->X_base_laser;
    const double heading = std::atan2(X_map_laser.linear()(1, 0), X_map_laser.linear()(0, 0));
    for (int b = 0; b < g.beams; ++b) {
      const RayHit hit = caster.cast({X_map_laser.translation().x(), X_map_laser.translation().y()},
                                     heading + g.beam_angle_rad(b), g.range_max_m);
      ASSERT_EQ(hit.hit, std::isfinite(ranges[static_cast<std::size_t>(b)])) << "beam " << b;
      if (!hit.hit) continue;
      ++hits;
      EXPECT_NEAR(ranges[static_cast<std::size_t>(b)], hit.distance_m, 1e-6) << "beam " << b;
    }
  }
  EXPECT_GT(hits, 400);
}

TEST(LaserScanner, ItsReadingsFollowTheBeamModel) {
  // From one pose in the office, 4000 scans; three beams (a wall near, one
  // far, and none within range) against the model at their true ranges: 1%
  // for the three together.
  const WorldDescription world = load_world(source_path("worlds/office.yaml"));
  const RobotDescription robot = load_robot(source_path("robots/pioneer3dx.urdf"));
  PhysicsWorld physics(world, PhysicsSettings{});
  LaserSettings settings;
  settings.enabled = true;
  settings.model.sigma_hit_m = 0.15;
  LaserScanner scanner(physics, robot, settings, RandomStream(2, "laser_histogram"));
  const Eigen::Isometry3d X_map_base = planar(-4.0, 0.0, 0.0);  // mid-corridor, facing east along it
  const std::vector<double> z_true = scanner.true_ranges(X_map_base);
  // The corridor's south wall beside the robot, along the corridor (nothing
  // within 8 m), and its north wall ahead on the left.
  const std::vector<int> beams = {0, 90, 60};
  std::vector<std::vector<double>> readings(beams.size());
  for (int scan = 0; scan < 4000; ++scan) {
    const LaserScan s = scanner.scan(0.0, X_map_base);
    ASSERT_EQ(s.ranges_m.size(), 181u);
    for (std::size_t k = 0; k < beams.size(); ++k) readings[k].push_back(s.ranges_m[static_cast<std::size_t>(beams[k])]);
  }
  for (std::size_t k = 0; k < beams.size(); ++k) {
    expect_readings_follow_the_model(scanner.model(), z_true[static_cast<std::size_t>(beams[k])], readings[k], 0.01 / 3);
  }
}

}  // namespace
}  // namespace driftlab
