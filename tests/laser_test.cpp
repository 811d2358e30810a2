// SPDX-License-Identifier: Apache-2.0
// The laser: its beam model (Thrun's four parts) against its own sampler and
// its integral, and the simulated scanner against the map and the model.
#include "sim/physics/laser_scanner.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/laser_beam_model.h"
#include "estimators/laser_field_moments.h"
#include "estimators/laser_likelihood.h"
#include "estimators/likelihood_field.h"
#include "estimators/free_space.h"
#include "estimators/laser_weigher.h"
#include "estimators/likelihood_field_batch.h"
#include "estimators/parallel_blocks.h"
#include "estimators/random_stream.h"
#include "estimators/scanner_poses.h"
#include "estimators/sine_table.h"
#include "estimators/simd_path.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/map_ray_caster.h"
#include "estimators/planar_pose.h"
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

// The office and the shipped Pioneer in Bullet, and the robot's laser on
// with its beam model's hit σ: what the tests below scan in.
struct OfficeWithLaser {
  WorldDescription world = load_world(source_path("worlds/office.yaml"));
  RobotDescription robot = load_robot(source_path("robots/pioneer3dx.urdf"));
  PhysicsWorld physics{world, PhysicsSettings{}};

  LaserScanner scanner(RandomStream random, double sigma_hit_m = LaserBeamModelParameters{}.sigma_hit_m) {
    LaserBeamModelParameters model;
    model.sigma_hit_m = sigma_hit_m;
    return scanner_reading(model, std::move(random));
  }
  // A scanner whose readings follow `model` (its range is the robot's laser's).
  LaserScanner scanner_reading(const LaserBeamModelParameters& model, RandomStream random) {
    LaserSettings settings;
    settings.enabled = true;
    settings.model = model;
    settings.model.range_max_m = robot.laser->range_max_m;
    return LaserScanner(physics, robot, settings, std::move(random));
  }
};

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
  OfficeWithLaser office;
  const WorldDescription& world = office.world;
  const RobotDescription& robot = office.robot;
  ASSERT_TRUE(robot.laser.has_value());
  LaserScanner scanner = office.scanner(RandomStream(1, "laser"));
  const LaserGeometry& g = scanner.geometry();
  EXPECT_EQ(g.beams, 181);
  EXPECT_NEAR(g.angle_increment_rad, M_PI / 180.0, 1e-15);
  const MapRayCaster caster(build_map(world));
  int hits = 0;
  for (const Eigen::Isometry3d& X_map_base : {planar(-8.0, 0.0, 0.0), planar(-2.5, 2.5, 1.2), planar(6.0, 6.0, -2.0)}) {
    const std::vector<double> ranges = scanner.true_ranges(X_map_base);
    const Eigen::Isometry3d X_map_laser = X_map_base * robot.laser->X_base_laser;
    const double heading = planar_heading(X_map_laser);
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
  OfficeWithLaser office;
  LaserScanner scanner = office.scanner(RandomStream(2, "laser_histogram"), 0.15);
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

// A beam nearer than range_min_m measures nothing: its reading is 0, below
// range_min as a driver reports it, never the range it could not measure.
TEST(LaserScanner, ABeamNearerThanItsMinimumRangeReadsZero) {
  OfficeWithLaser office;
  office.robot.laser->range_min_m = 1.5;
  LaserScanner scanner = office.scanner(RandomStream(4, "laser_min"), 0.01);
  const Eigen::Isometry3d X_map_base = planar(-4.0, 0.0, 0.0);  // mid-corridor: its walls within 1.5 m on both sides
  const std::vector<double> z_true = scanner.true_ranges(X_map_base);
  int near = 0, far = 0;
  for (int scan = 0; scan < 20; ++scan) {
    const LaserScan s = scanner.scan(0.0, X_map_base);
    for (std::size_t b = 0; b < s.ranges_m.size(); ++b) {
      EXPECT_TRUE(s.ranges_m[b] == 0.0f || s.ranges_m[b] >= 1.5f) << "beam " << b << ": " << s.ranges_m[b];
      if (z_true[b] < 1.4) near += s.ranges_m[b] == 0.0f;
      if (std::isfinite(z_true[b]) && z_true[b] > 1.6) far += s.ranges_m[b] != 0.0f;
    }
  }
  EXPECT_GT(near, 20 * 10) << "the walls beside the robot read 0";
  EXPECT_GT(far, 20 * 10) << "the rest still read";
}

// The distance from a point to a rectangle found another way than the
// field's: 0 inside, else the nearest of its four edges (point to segment).
double brute_distance(const MapRectangle& r, const Eigen::Vector2d& p) {
  if (r.contains(p)) return 0.0;
  const std::vector<Eigen::Vector2d> corners = r.corners();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d a = corners[i], ab = corners[(i + 1) % corners.size()] - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

// How deep a point lies inside the obstacles taken together, found another
// way than the field's: the shortest of the ways out towards every point
// the nearest way out can end on (the foot of the perpendicular on every
// edge, every corner, every crossing of two edges: where a way out through
// a concave corner ends), each walked out of one rectangle after another
// until it stands in none (exact along a direction: a rectangle's exit is a
// slab's).
double brute_depth(const std::vector<MapRectangle>& rectangles, const Eigen::Vector2d& p, double cap) {
  std::vector<Eigen::Vector2d> directions;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges;
  for (const MapRectangle& r : rectangles) {
    const std::vector<Eigen::Vector2d> corners = r.corners();
    for (std::size_t i = 0; i < corners.size(); ++i) edges.emplace_back(corners[i], corners[(i + 1) % corners.size()]);
  }
  const auto towards = [&](const Eigen::Vector2d& q) {
    if ((q - p).norm() > 1e-12) directions.push_back((q - p).normalized());
  };
  for (const auto& [a, b] : edges) {
    towards(a);
    const double along = (p - a).dot(b - a) / (b - a).squaredNorm();
    if (along > 0.0 && along < 1.0) towards(a + along * (b - a));
    for (const auto& [c, d] : edges) {
      // a + t(b − a) = c + u(d − c), both within their edges.
      const Eigen::Vector2d r = b - a, s = d - c;
      const double cross = r.x() * s.y() - r.y() * s.x();
      if (std::abs(cross) < 1e-15) continue;
      const double t = ((c - a).x() * s.y() - (c - a).y() * s.x()) / cross, u = ((c - a).x() * r.y() - (c - a).y() * r.x()) / cross;
      if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) towards(a + t * r);
    }
  }
  double best = cap;
  for (const Eigen::Vector2d& direction : directions) {
    double t = 0.0;
    for (bool inside = true; inside && t < best;) {
      inside = false;
      for (const MapRectangle& r : rectangles) {
        const Eigen::Vector2d q = p + t * direction;
        if (!r.contains(q)) continue;
        // Leave r along the direction: the nearer of its two slabs' exits, in its frame.
        const double c = std::cos(r.yaw_rad), s = std::sin(r.yaw_rad);
        const Eigen::Vector2d local(c * (q - r.center_m).x() + s * (q - r.center_m).y(),
                                    -s * (q - r.center_m).x() + c * (q - r.center_m).y());
        const Eigen::Vector2d d(c * direction.x() + s * direction.y(), -s * direction.x() + c * direction.y());
        double exit = std::numeric_limits<double>::infinity();
        for (int axis = 0; axis < 2; ++axis) {
          if (d[axis] > 1e-12) exit = std::min(exit, (r.half_extents_m[axis] - local[axis]) / d[axis]);
          if (d[axis] < -1e-12) exit = std::min(exit, (-r.half_extents_m[axis] - local[axis]) / d[axis]);
        }
        t += exit + 1e-12;
        inside = true;
      }
    }
    best = std::min(best, t);
  }
  return best;
}

// The distance from a point to the nearest obstacle's surface, found
// independently: the nearest rectangle's edges outside, the depth inside; capped.
double brute_surface_distance(const std::vector<MapRectangle>& rectangles, const Eigen::Vector2d& p, double cap) {
  double outside = cap;
  for (const MapRectangle& r : rectangles) outside = std::min(outside, brute_distance(r, p));
  return outside > 0.0 ? outside : brute_depth(rectangles, p, cap);
}

// The field's distances against distances found independently, at every
// cell centre: to the nearest rectangle (its edges, above), capped, and
// inside, the depth to the obstacles' outline. Walls whose faces lie on cell
// lines and off them, a wall 1 cm thin that no centre lies inside, and a
// wall in two abutting pieces with a post over its end (their faces inside
// the wall are no surface); then either side of a wall, which must agree
// (+x and +y faces no further than -x and -y), and inside.
TEST(LikelihoodField, ItsDistancesAreExactToTheObstaclesOnCellLinesAndOff) {
  LaserBeamModelParameters model;
  LikelihoodFieldSettings settings;
  settings.cell_m = 0.05, settings.max_distance_m = 0.6, settings.margin_m = 0.5;
  for (const double offset : {0.0, 0.013, 0.025}) {
    Map2D map;
    // The field starts half a metre before the thick wall's -x face and its foot: its faces, and the slab's
    // ±x faces, lie on cell lines; the slab's ±y faces do with offset 0 only.
    const MapRectangle thick{{0.1 + offset, 1.0}, {0.1, 1.0}, 0.0};          // x in [offset, 0.2 + offset], y in [0, 2]
    const MapRectangle slab{{1.5 + offset, 0.2 + offset}, {1.0, 0.15}, 0.0};  // y in [0.05 + offset, 0.35 + offset]
    const MapRectangle thin{{1.5, 1.51}, {0.79, 0.005}, 0.0};               // 1 cm
    const MapRectangle piece_a{{2.9, 0.6}, {0.4, 0.1}, 0.0}, piece_b{{3.7, 0.6}, {0.4, 0.1}, 0.0};  // abutting at x = 3.3
    const MapRectangle post{{4.05, 0.9}, {0.1, 0.4}, 0.0};                  // over piece_b's end
    const std::vector<MapRectangle> all{thick, slab, thin, piece_a, piece_b, post};
    for (const MapRectangle& r : all) map.add_rectangle(r);
    const LikelihoodField field(map, model, settings);
    const double x0 = offset - 0.5, y0 = -0.5;
    int inside = 0;
    for (int y = 0; y < field.rows(); ++y) {
      for (int x = 0; x < field.columns(); ++x) {
        const Eigen::Vector2d c(x0 + (x + 0.5) * 0.05, y0 + (y + 0.5) * 0.05);
        const double expected = brute_surface_distance(all, c, 0.6);
        const bool within = std::any_of(all.begin(), all.end(), [&](const MapRectangle& r) { return r.contains(c); });
        inside += within;
        ASSERT_NEAR(field.distance_m(c.x(), c.y()), expected, within ? 2e-6 : 1e-6)
            << "offset " << offset << ", cell centre (" << c.x() << ", " << c.y() << ")" << (within ? " inside" : "");
      }
    }
    ASSERT_GT(inside, 300);  // the walls' and the post's inner cells
    if (offset == 0.0) {
      EXPECT_FLOAT_EQ(field.distance_m(-0.125, 1.0), 0.125f);  // 0.125 m before the -x face
      EXPECT_FLOAT_EQ(field.distance_m(0.325, 1.0), 0.125f);   // and after the +x face
      EXPECT_FLOAT_EQ(field.distance_m(1.5, -0.075), field.distance_m(1.5, 0.475));  // the slab's -y and +y faces
      EXPECT_FLOAT_EQ(field.distance_m(1.5, 1.575), 0.06f);    // above the thin wall's top face, 1.515
      EXPECT_FLOAT_EQ(field.distance_m(0.025, 1.0), 0.025f);   // inside the thick wall, by its -x face
      EXPECT_FLOAT_EQ(field.distance_m(0.175, 1.0), 0.025f);   // and by its +x face
      EXPECT_FLOAT_EQ(field.distance_m(3.275, 0.625), 0.075f);  // by the pieces' shared face, 0.025 away: no surface
      EXPECT_FLOAT_EQ(field.distance_m(4.025, 0.575), 0.075f);  // where the post meets piece_b: its -y face
    }
  }
}

// A wall and a turned box, on a field of 10 cm cells reaching 1 m past
// them, distances capped at 1.5 m, σ 0.2 m.
struct WallAndTurnedBox {
  Map2D map = [] {
    Map2D m;
    m.add_rectangle({{0.0, 0.0}, {0.05, 2.0}, 0.0});
    m.add_rectangle({{3.0, 1.0}, {0.3, 0.2}, 0.4});
    return m;
  }();
  LaserBeamModelParameters model = [] {
    LaserBeamModelParameters p;
    p.sigma_hit_m = 0.2;
    return p;
  }();
  LikelihoodField field{map, model, LikelihoodFieldSettings{0.1, 1.5, 1.0}};
};

TEST(LikelihoodField, ItsLogLikelihoodsAreTheModelsAtTheExactDistances) {
  // A wall and a turned box: every other cell's distance against the
  // brute-force distance to the nearer rectangle (inside, the depth), and the log-likelihood from it.
  const WallAndTurnedBox scene;
  const Map2D& map = scene.map;
  const LaserBeamModelParameters& model = scene.model;
  const LikelihoodField& field = scene.field;
  const double x0 = -0.05 - 1.0, y0 = -2.0 - 1.0;  // the field's corner: the bounds less the margin
  for (int y = 0; y < field.rows(); y += 2) {
    for (int x = 0; x < field.columns(); x += 2) {
      const Eigen::Vector2d c(x0 + (x + 0.5) * 0.1, y0 + (y + 0.5) * 0.1);
      const double expected = brute_surface_distance(map.rectangles(), c, 1.5);
      ASSERT_NEAR(field.distance_m(c.x(), c.y()), expected, 2e-6) << x << ", " << y;
      const double p = model.z_hit * std::exp(-0.5 * expected * expected / 0.04) + model.z_rand / model.range_max_m;
      // At a cell centre the interpolation is the cell's own value (not at the edge rows and columns, which blend with what lies past the field).
      if (x > 0 && y > 0 && x + 1 < field.columns() && y + 1 < field.rows()) {
        ASSERT_NEAR(field.log_likelihood(c.x(), c.y()), std::log(p), 5e-5);  // a float table
      }
    }
  }
  // Between centres, the peak less the square of the blend of the four
  // centres' roots √(ℓ(0) − ℓ(d)) (all outside obstacles here, by the turned box).
  const auto log_p = [&](double d) {
    return std::log(model.z_hit * std::exp(-0.5 * d * d / 0.04) + model.z_rand / model.range_max_m);
  };
  const Eigen::Vector2d a(x0 + 33.5 * 0.1, y0 + 36.5 * 0.1);
  const auto d = [&](double dx, double dy) { return brute_surface_distance(map.rectangles(), a + Eigen::Vector2d(dx, dy), 1.5); };
  const auto root = [&](double dx, double dy) { return std::sqrt(log_p(0.0) - log_p(d(dx, dy))); };
  ASSERT_GT(std::min({d(0, 0), d(0.1, 0), d(0, 0.1), d(0.1, 0.1)}), 0.0);
  ASSERT_LT(std::max({d(0, 0), d(0.1, 0), d(0, 0.1), d(0.1, 0.1)}), 1.0);  // none capped
  const double bottom = root(0, 0) + 0.25 * (root(0.1, 0) - root(0, 0));
  const double top = root(0, 0.1) + 0.25 * (root(0.1, 0.1) - root(0, 0.1));
  const double blend = bottom + 0.7 * (top - bottom);
  EXPECT_NEAR(field.log_likelihood(a.x() + 0.025, a.y() + 0.07), log_p(0.0) - blend * blend, 5e-5);
  // Past the field's edge: the capped distance's.
  const double far = model.z_hit * std::exp(-0.5 * 1.5 * 1.5 / 0.04) + model.z_rand / model.range_max_m;
  EXPECT_NEAR(field.log_likelihood(100.0, 100.0), std::log(far), 1e-6);
}

// Either side of a face that lies on a cell line, an endpoint scores by its
// own distance to the face, within the float table's 5e-5: the two cell
// centres beside it are equally far from it (one inside the wall, one out),
// so a blend of their scores would be level across the face, where a blend
// of their signed roots (linear in the distance there) is the endpoint's.
TEST(LikelihoodField, AFaceOnACellLineScoresEndpointsByTheirOwnDistanceEitherSide) {
  const WallAndTurnedBox scene;
  const LaserBeamModelParameters& model = scene.model;
  const auto log_p = [&](double d) {
    return std::log(model.z_hit * std::exp(-0.5 * d * d / 0.04) + model.z_rand / model.range_max_m);
  };
  // The wall's +x face, x = 0.05, lies on a cell line (the field starts at x = -1.05, cells of 0.1 m).
  double before = -std::numeric_limits<double>::infinity();
  for (const double past_face : {-0.045, -0.03, -0.02, -0.01, -0.004, 0.0}) {
    for (const double y : {-1.23, 0.0, 0.55, 1.5}) {
      EXPECT_NEAR(scene.field.log_likelihood(0.05 + past_face, y), log_p(std::abs(past_face)), 5e-5) << past_face << ", " << y;
      EXPECT_NEAR(scene.field.log_likelihood(0.05 - past_face, y), log_p(std::abs(past_face)), 5e-5) << -past_face << ", " << y;
    }
    // Nearer the face, a better score: the peak is at the face, not level either side.
    const double here = scene.field.log_likelihood(0.05 + past_face, 0.55);
    EXPECT_GT(here, before + 1e-5) << past_face;
    before = here;
  }
}

// The batch's answer for one pose, written out here from the field's
// single read: what every vector path must give to the bit.
double plain_sum(const LikelihoodField& field, const std::vector<double>& u, const std::vector<double>& v, double x,
                 double y, double c, double s) {
  double sum = 0.0;
  for (std::size_t b = 0; b < u.size(); ++b) sum += field.log_likelihood(x + c * u[b] - s * v[b], y + s * u[b] + c * v[b]);
  return sum;
}

std::uint64_t bits_of(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

TEST(LikelihoodFieldBatch, EveryVectorPathGivesThePlainLoopsBitsInsideOutsideAndOnTheEdges) {
  const WallAndTurnedBox scene;
  const LikelihoodField& field = scene.field;
  const LikelihoodField::Lookup lookup = field.lookup();
  // Poses over the field and past it on every side, headings all round, beams up to 4 m.
  RandomStream random(11, "batch");
  const int most_poses = 1003;
  std::vector<double> x, y, c, s;
  for (int i = 0; i < most_poses; ++i) {
    const double theta = 2.0 * M_PI * random.uniform01();
    x.push_back(-4.0 + 11.0 * random.uniform01()), y.push_back(-6.0 + 12.0 * random.uniform01());
    c.push_back(std::cos(theta)), s.push_back(std::sin(theta));
  }
  // Poses whose first endpoint lies on the field's first and last cell
  // centres with a neighbour (the bounds test's edges), on a cell line, and
  // on nothing a number can say.
  const double first_x = (lookup.centre_x) / lookup.inverse_cell_m, first_y = lookup.centre_y / lookup.inverse_cell_m;
  const double last_x = (lookup.centre_x + lookup.last_x) / lookup.inverse_cell_m;
  const double last_y = (lookup.centre_y + lookup.last_y) / lookup.inverse_cell_m;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<double, double>> edges{
      {first_x, first_y}, {last_x, last_y}, {std::nextafter(last_x, 0.0), std::nextafter(last_y, 0.0)},
      {std::nextafter(first_x, -inf), first_y}, {0.05, 0.3}, {nan, 0.0}, {0.0, nan}, {inf, 0.0}, {-inf, 0.0}, {1e300, -1e300}};
  for (std::size_t k = 0; k < edges.size(); ++k) {
    x[k * 3] = edges[k].first, y[k * 3] = edges[k].second, c[k * 3] = 1.0, s[k * 3] = 0.0;
  }
  std::vector<double> u{0.0}, v{0.0};  // the first beam ends at the scanner
  for (int b = 1; b < 30; ++b) {
    const double a = 2.0 * M_PI * random.uniform01(), range = 4.0 * random.uniform01();
    u.push_back(range * std::cos(a)), v.push_back(range * std::sin(a));
  }
  std::size_t inside = 0, outside = 0;
  for (int i = 0; i < most_poses; ++i) {
    for (std::size_t b = 0; b < u.size(); ++b) {
      const double ex = x[i] + c[i] * u[b] - s[i] * v[b], ey = y[i] + s[i] * u[b] + c[i] * v[b];
      (field.log_likelihood(ex, ey) == lookup.far_log_likelihood ? outside : inside) += 1;
    }
  }
  ASSERT_GT(inside, outside / 4) << "the poses must reach in";  // both branches, many times over
  ASSERT_GT(outside, inside / 4) << "and out";
  std::cout << "paths on this processor:";
  for (const SimdPath path : simd_paths_available()) std::cout << " " << simd_path_name(path);
  std::cout << "\n";
  // Lane counts' remainders (0-9, 15-17) and the beam counts a scan may have.
  for (const std::size_t beams : {0u, 1u, 2u, 7u, 30u}) {
    const std::vector<double> beam_u(u.begin(), u.begin() + beams), beam_v(v.begin(), v.begin() + beams);
    for (const std::size_t count : {0u, 1u, 3u, 4u, 5u, 7u, 8u, 9u, 15u, 16u, 17u, 1003u}) {
      for (const SimdPath path : simd_paths_available()) {
        std::vector<double> sums(count + 1, -123.0);
        sum_field_log_likelihoods(lookup, {beam_u.data(), beam_v.data(), beams}, {x.data(), y.data(), c.data(), s.data(), count},
                                  sums.data(), path);
        for (std::size_t i = 0; i < count; ++i) {
          ASSERT_EQ(bits_of(sums[i]), bits_of(plain_sum(field, beam_u, beam_v, x[i], y[i], c[i], s[i])))
              << simd_path_name(path) << ": pose " << i << " of " << count << ", " << beams << " beams";
        }
        ASSERT_EQ(sums[count], -123.0) << "no write past the last pose";
      }
    }
  }
  // A path the processor lacks is refused, not run.
  for (const SimdPath path : {SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (simd_path_available(path)) continue;
    double sum = 0.0;
    EXPECT_THROW(sum_field_log_likelihoods(lookup, {u.data(), v.data(), 1}, {x.data(), y.data(), c.data(), s.data(), 1},
                                           &sum, path),
                 std::invalid_argument);
  }
}

TEST(SimdPath, DriftlabSimdCapsTheWidestPathAndAnUnknownNameCapsNothing) {
  using P = SimdPath;
  const std::vector<P> all{P::kScalar, P::kAvx2, P::kAvx512};
  EXPECT_EQ(simd_paths_capped(all, nullptr), all);
  EXPECT_EQ(simd_paths_capped(all, "scalar"), std::vector<P>{P::kScalar});
  EXPECT_EQ(simd_paths_capped(all, "avx2"), (std::vector<P>{P::kScalar, P::kAvx2}));
  EXPECT_EQ(simd_paths_capped(all, "avx512"), all);
  EXPECT_EQ(simd_paths_capped({P::kScalar, P::kAvx2}, "avx512"), (std::vector<P>{P::kScalar, P::kAvx2}));
  EXPECT_EQ(simd_paths_capped(all, "sse9"), all);  // refused where it is read (simd_cap_error)
  EXPECT_EQ(simd_paths_capped(all, ""), all);
  for (const P path : all) EXPECT_EQ(simd_path_named(simd_path_name(path)), path);
  EXPECT_FALSE(simd_path_named("AVX2").has_value());
}

TEST(ScannerPoses, EveryVectorPathGivesTheSineTablesAndPose2sBits) {
  // Headings all round and far past it, on table entries and between, ±0,
  // with samples chosen out of order and some left out.
  RandomStream random(12, "scanner poses");
  std::vector<Pose2> samples;
  for (int i = 0; i < 1000; ++i) {
    const double scale = i % 3 == 0 ? 1e6 : 4.0;
    samples.push_back({-20.0 + 40.0 * random.uniform01(), -20.0 + 40.0 * random.uniform01(), scale * (random.uniform01() - 0.5)});
  }
  const double step = 2.0 * M_PI / SineTable::kSteps;
  for (const double theta : {0.0, -0.0, step, 0.5 * step, -0.5 * step, M_PI, -M_PI, 1e12, -1e12}) samples.push_back({1.0, 2.0, theta});
  std::vector<std::uint32_t> chosen;
  for (std::uint32_t i = 0; i < samples.size(); ++i) {
    if (i % 7 != 3) chosen.push_back(static_cast<std::uint32_t>(samples.size() - 1 - i));
  }
  const SineTable& trig = SineTable::instance();
  for (const Pose2 X : {Pose2{0.0, 0.0, 0.0}, Pose2{0.12, -0.03, 0.0}, Pose2{0.2, 0.05, -2.9}}) {
    for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{5}, std::size_t{7},
                                    std::size_t{8}, std::size_t{9}, std::size_t{17}, chosen.size()}) {
      for (const SimdPath path : simd_paths_available()) {
        std::vector<double> x(count + 1, -1.0), y(count + 1, -1.0), c(count + 1, -1.0), s(count + 1, -1.0);
        scanner_poses_of(samples.data(), chosen.data(), count, X, {x.data(), y.data(), c.data(), s.data()}, path);
        for (std::size_t k = 0; k < count; ++k) {
          const Pose2& p = samples[chosen[k]];
          double pc, ps, lc, ls;
          trig.sincos(p.theta_rad, &pc, &ps);
          trig.sincos(p.theta_rad + X.theta_rad, &lc, &ls);
          ASSERT_EQ(bits_of(x[k]), bits_of(p.x_m + pc * X.x_m - ps * X.y_m)) << simd_path_name(path) << " " << k;
          ASSERT_EQ(bits_of(y[k]), bits_of(p.y_m + ps * X.x_m + pc * X.y_m)) << simd_path_name(path) << " " << k;
          ASSERT_EQ(bits_of(c[k]), bits_of(lc)) << simd_path_name(path) << " " << k << " at " << p.theta_rad;
          ASSERT_EQ(bits_of(s[k]), bits_of(ls)) << simd_path_name(path) << " " << k << " at " << p.theta_rad;
        }
        ASSERT_EQ(x[count], -1.0) << "no write past the last";
      }
    }
  }
}

// The laser's whole sensor update on each vector path: the same weights to
// the bit, over a set with samples in walls, outside the building and of
// weight zero (left out of the batch), in blocks of uneven fill.
TEST(LaserWeigher, EveryVectorPathGivesTheSameWeights) {
  OfficeWithLaser office;
  LaserScanner scanner = office.scanner(RandomStream(7, "laser"));
  const Map2D map = build_map(office.world);
  const MclSettings mcl;
  const FreeSpace space(map, mcl.map_cell_m, mcl.clearance_m);
  RandomStream random(8, "weigher poses");
  Eigen::Vector2d lo, hi;
  map.bounds(&lo, &hi);
  std::vector<Pose2> poses;
  std::vector<double> weights;
  for (int i = 0; i < 2500; ++i) {
    // Two in three over the free space; the rest anywhere round the map, walls and outside included.
    poses.push_back(i % 3 != 0 ? space.sample_pose(random)
                               : Pose2{lo.x() - 1.0 + (hi.x() - lo.x() + 2.0) * random.uniform01(),
                                       lo.y() - 1.0 + (hi.y() - lo.y() + 2.0) * random.uniform01(), 7.0 * random.uniform01()});
    weights.push_back(i % 11 == 0 ? 0.0 : 0.5 + random.uniform01());
  }
  const LaserScan scan = scanner.scan(0.0, planar(-2.5, 2.5, 1.2));
  SampledPoseSettings every_scan;
  every_scan.update_distance_m = every_scan.update_angle_rad = 0.0;
  std::vector<std::vector<double>> results;
  for (const SimdPath path : simd_paths_available()) {
    LaserWeigher weigher(map, space, scanner.geometry(), LaserModelSettings{}, every_scan);
    weigher.use_simd_path(path);
    SampleSet samples(poses, weights);
    ParallelBlocks threads(2);
    const Weighing weighing = weigher.weigh_scan(scan, {samples, threads, Pose2{0.05, -0.01, 0.02}, Pose2{}});
    ASSERT_EQ(weighing.outcome, Weighing::Outcome::kWeighed);
    results.push_back(samples.weights());
    results.back().push_back(weighing.total.weight);
    results.back().push_back(weighing.log_mean_likelihood);
  }
  std::size_t zero = 0, positive = 0;
  for (const double w : results[0]) (w > 0.0 ? positive : zero) += 1;
  ASSERT_GT(zero, 500u) << "samples left out";  // the walls, outside and the zero weights
  ASSERT_GT(positive, 100u) << "and samples weighed";
  for (std::size_t p = 1; p < results.size(); ++p) {
    for (std::size_t i = 0; i < results[0].size(); ++i) {
      ASSERT_EQ(bits_of(results[p][i]), bits_of(results[0][i])) << simd_path_name(simd_paths_available()[p]) << " " << i;
    }
  }
}

TEST(LaserLikelihood, TheTruePoseScoresHighestAndBeamsAreSubsampledEvenly) {
  OfficeWithLaser office;
  const RobotDescription& robot = office.robot;
  LaserScanner scanner = office.scanner(RandomStream(4, "laser"));
  const Map2D map = build_map(office.world);
  const Eigen::Isometry3d X_map_base = planar(-2.5, 2.5, 1.2);  // in a room
  const LaserScan scan = scanner.scan(0.0, X_map_base);
  const Eigen::Isometry3d X_map_laser = X_map_base * robot.laser->X_base_laser;
  const double x = X_map_laser.translation().x(), y = X_map_laser.translation().y(), theta = 1.2;
  for (const auto model : {LaserModelSettings::Model::kLikelihoodField, LaserModelSettings::Model::kBeam}) {
    LaserModelSettings ls;
    ls.model = model;
    ls.max_beams = 19;
    LaserLikelihood likelihood(map, scanner.geometry(), ls);
    ASSERT_TRUE(likelihood.set_scan(scan));
    EXPECT_LE(likelihood.beams_used(), 19u);
    EXPECT_GE(likelihood.beams_used(), 15u);  // some may read max range (the field leaves those out)
    const double at_truth = likelihood.log_likelihood(x, y, std::cos(theta), std::sin(theta));
    for (const auto& [dx, dy, dtheta] : {std::tuple{0.3, 0.0, 0.0}, {0.0, -0.3, 0.0}, {0.0, 0.0, 0.15}, {1.0, 1.0, 0.5}}) {
      EXPECT_GT(at_truth, likelihood.log_likelihood(x + dx, y + dy, std::cos(theta + dtheta), std::sin(theta + dtheta)))
          << static_cast<int>(model) << ": " << dx << ", " << dy << ", " << dtheta;
    }
    // A scan of another laser's beam count is refused.
    LaserScan short_scan = scan;
    short_scan.ranges_m.pop_back();
    EXPECT_FALSE(likelihood.set_scan(short_scan));
  }
}

// The field's per-scan moments (laser_field_moments.h) against scans that
// follow the model they assume: at each pose, 1500 scans from a scanner
// reading as the filter's laser model says, each scan's score standardized
// by the moments of its own used beams. Right moments give a mean of 0
// (standard error 1/√1500 = 0.026: bound 0.13, 5 of them) and a variance of
// 1 (the standardized score is nearly normal, a sum of 30 beams: standard
// error √(2/1500) = 0.037; bound 0.15, 4 of them). A bin of the sum or a
// beam's conditioning wrong by a tenth of a nat moves the mean past the bound.
TEST(LaserFieldMoments, TheFieldsScoreOfScansThatFollowTheModelHasTheMomentsDerived) {
  OfficeWithLaser office;
  const Map2D map = build_map(office.world);
  const LaserModelSettings ls;  // σ 0.2, z_hit 0.85: the filter's own belief, which the scans now follow
  LaserScanner scanner = office.scanner_reading(ls.beam, RandomStream(9, "moments"));
  LaserLikelihood likelihood(map, scanner.geometry(), ls);
  LaserBeamModelParameters sensor = ls.beam;
  sensor.range_max_m = scanner.geometry().range_max_m;
  const LaserBeamModel model(sensor);
  const int scans = 1500;
  // In a room, in the corridor facing along it, and near a wall (beams short and long, some past the range).
  for (const auto& [x, y, theta] : {std::tuple{-2.5, 2.5, 1.2}, {-6.0, 0.2, 0.0}, {1.0, -2.0, 2.5}}) {
    const Eigen::Isometry3d X_map_base = planar(x, y, theta);
    const Eigen::Isometry3d X_map_laser = X_map_base * office.robot.laser->X_base_laser;
    const double lx = X_map_laser.translation().x(), ly = X_map_laser.translation().y();
    double sum = 0.0, squares = 0.0, mean_score = 0.0;
    for (int k = 0; k < scans; ++k) {
      ASSERT_TRUE(likelihood.set_scan(scanner.scan(0.1 * k, X_map_base)));
      const double score = likelihood.log_likelihood(lx, ly, std::cos(theta), std::sin(theta));
      const FieldScoreMoments expected = likelihood.field_score_moments(lx, ly, std::cos(theta), std::sin(theta), model);
      ASSERT_GT(expected.variance, 0.0);
      const double z = (score - expected.mean) / std::sqrt(expected.variance);
      sum += z, squares += z * z, mean_score += score / scans;
    }
    const double mean = sum / scans, variance = squares / scans - mean * mean;
    std::printf("[ figure ] field score at (%.1f, %.1f, %.1f): mean %.2f nats over %zu beams; standardized mean %.4f, variance %.4f\n",
                x, y, theta, mean_score, likelihood.beams_used(), mean, variance);
    EXPECT_NEAR(mean, 0.0, 0.13) << x << ", " << y;
    EXPECT_NEAR(variance, 1.0, 0.15) << x << ", " << y;
  }
}

// Scans a laser filter cannot weigh (another laser's beam count) are
// refused, the first named and the rest counted as scans, not sonar readings.
TEST(MonteCarloLocalization, OnTheLaserRefusedScansAreCountedAsScans) {
  OfficeWithLaser office;
  LaserScanner scanner = office.scanner(RandomStream(5, "laser"));
  const auto map = std::make_shared<const Map2D>(build_map(office.world));
  MclSettings settings;
  settings.sensor = MclSettings::Sensor::kLaser;
  SampledPoseSettings samples;
  samples.count = 100;
  MonteCarloLocalization filter("mcl", office.robot.nominal_geometry(), OdometryErrorModel{}, OdometryCorrection{},
                                {-6.0, 0.2, 0.0}, samples, RandomStream(6, "mcl"), map, {}, settings, scanner.geometry());
  for (int k = 0; k < 3; ++k) {
    LaserScan scan = scanner.scan(0.1 * (k + 1), planar(-6.0, 0.2, 0.0));
    scan.ranges_m.pop_back();
    filter.on_laser_scan(scan);
  }
  const std::vector<EstimatorEvent> events = filter.events();
  ASSERT_EQ(events.size(), 2u);  // the first, then the count
  EXPECT_NE(events[0].what.find("rejected a laser scan whose beam count is not the laser's"), std::string::npos);
  EXPECT_EQ(events[1].what, "3 laser scans rejected in all");
}

TEST(MonteCarloLocalization, OnTheLaserItsSetIsBitIdenticalForAnyThreadCount) {
  OfficeWithLaser office;
  const RobotDescription& robot = office.robot;
  LaserScanner scanner = office.scanner(RandomStream(5, "laser"));
  const auto map = std::make_shared<const Map2D>(build_map(office.world));
  std::vector<std::vector<Pose2>> poses;
  std::vector<LaserScan> scans;  // the same scans for every filter
  for (int k = 0; k < 20; ++k) scans.push_back(scanner.scan(0.1 * (k + 1), planar(-6.0 + 0.1 * k, 0.2, 0.0)));
  for (const int threads : {1, 2, 3}) {
    MclSettings settings;
    settings.sensor = MclSettings::Sensor::kLaser;
    settings.global = true;
    settings.threads = threads;
    SampledPoseSettings samples;
    samples.count = 5000;
    samples.update_distance_m = 0.0;
    MonteCarloLocalization filter("mcl", robot.nominal_geometry(), OdometryErrorModel{}, OdometryCorrection{}, {},
                                  samples, RandomStream(6, "mcl"), map, {}, settings, scanner.geometry());
    for (int k = 0; k < 20; ++k) {
      filter.on_odometry(0.1 * (k + 1), {0.1, 0.0, 0.0});
      filter.on_laser_scan(scans[static_cast<std::size_t>(k)]);
    }
    poses.push_back(filter.sample_set()->poses());
  }
  for (std::size_t t = 1; t < poses.size(); ++t) {
    ASSERT_EQ(poses[t].size(), poses[0].size());
    for (std::size_t i = 0; i < poses[0].size(); ++i) {
      ASSERT_EQ(poses[t][i].x_m, poses[0][i].x_m) << "threads " << t + 1 << " sample " << i;
      ASSERT_EQ(poses[t][i].theta_rad, poses[0][i].theta_rad);
    }
  }
}

}  // namespace
}  // namespace driftlab
