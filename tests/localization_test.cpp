// SPDX-License-Identifier: Apache-2.0
// Global localization's pieces: the free space samples start from, the
// precomputed sonar cone table, the tabulated reading likelihood, and the
// filter finding, tracking and recovering the robot.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/free_space.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/random_stream.h"
#include "estimators/consistency_monitor.h"
#include "estimators/sample_clusters.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "estimators/statistics.h"
#include "sim/model/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

std::shared_ptr<const Map2D> office_map() {
  static const auto map = std::make_shared<const Map2D>(build_map(load_world(testing::source_path("worlds/office.yaml"))));
  return map;
}

using driftlab::testing::square_room;

TEST(FreeSpace, ASquareRoomIsFreeInsideItsClearance) {
  // Inside the faces at ±2, with 0.2 m clearance: the centres within ±1.8.
  const FreeSpace space(square_room(), 0.05, 0.2);
  EXPECT_TRUE(space.is_free({0.0, 0.0}));
  EXPECT_TRUE(space.is_free({1.77, -1.77}));
  EXPECT_FALSE(space.is_free({1.83, 0.0}));   // within the clearance of the east wall
  EXPECT_FALSE(space.is_free({2.05, 0.0}));   // inside the wall
  EXPECT_FALSE(space.is_free({2.5, 0.0}));    // outside the room
  EXPECT_FALSE(space.enclosed(space.cell_of({2.5, 0.0})));
  EXPECT_TRUE(space.enclosed(space.cell_of({1.9, 0.0})));
  // 3.6 m × 3.6 m of centres, to within a row of cells on each side.
  EXPECT_NEAR(space.free_area_m2(), 3.6 * 3.6, 4 * 3.6 * 0.05);
}

TEST(FreeSpace, TheOfficeExcludesTheOutsideAndTheDesks) {
  const FreeSpace space(*office_map(), 0.05, 0.2);
  EXPECT_TRUE(space.is_free({-4.0, 0.0}));    // main corridor
  EXPECT_TRUE(space.is_free({6.0, 8.0}));     // north corridor
  EXPECT_TRUE(space.is_free({9.0, 4.0}));     // a room east of it
  EXPECT_FALSE(space.is_free({-7.0, 3.5}));   // inside a desk
  EXPECT_FALSE(space.is_free({0.0, 8.0}));    // outside the building, north of the rooms
  EXPECT_FALSE(space.is_free({8.0, -3.0}));   // outside, south-east
  // Rooms and corridors cover about 212 m²; the clearance band takes its share.
  EXPECT_GT(space.free_area_m2(), 120.0);
  EXPECT_LT(space.free_area_m2(), 212.0);
}

TEST(FreeSpace, SampledPosesAreUniformOverTheFreeArea) {
  // The room's free square split into 4 quadrants: counts agree with 1/4
  // each (Pearson χ², 3 dof, p > 0.01), headings likewise over 4 quadrants.
  const FreeSpace space(square_room(), 0.05, 0.2);
  RandomStream random(5, "free space");
  std::vector<double> quadrant(4, 0.0), heading(4, 0.0);
  const int n = 8000;
  for (int i = 0; i < n; ++i) {
    const Pose2 p = space.sample_pose(random);
    ASSERT_TRUE(space.is_free({p.x_m, p.y_m}));
    quadrant[(p.x_m > 0.0) * 2 + (p.y_m > 0.0)] += 1.0;
    heading[std::min(3, static_cast<int>((p.theta_rad + M_PI) / (M_PI / 2.0)))] += 1.0;
  }
  const std::vector<double> expected(4, n / 4.0);
  EXPECT_LT(testing::pearson_chi_square(quadrant, expected).statistic, 11.34);  // χ²₃ 99%
  EXPECT_LT(testing::pearson_chi_square(heading, expected).statistic, 11.34);
}

TEST(SonarConeTable, LooksUpWhatTheConeCastsWithinACentimetreMostly) {
  // Random poses in the office's free space: the table's (d, φ) against the
  // cone cast exactly from the same pose.
  const auto map = office_map();
  const FreeSpace space(*map, 0.1, 0.2);  // MclSettings' cells
  const SonarConeTable table(*map, space, SonarConeTableSettings{});
  RandomStream random(9, "cone table");
  int both = 0, close = 0, agree_on_surface = 0;
  const int n = 20000;
  std::vector<double> errors;
  for (int i = 0; i < n; ++i) {
    const Pose2 p = space.sample_pose(random);
    const BeamEcho looked_up = table.echo(p.x_m, p.y_m, p.theta_rad);
    const BeamEcho cast = table.cast(p.x_m, p.y_m, p.theta_rad);
    agree_on_surface += looked_up.surface == cast.surface;
    if (looked_up.surface && cast.surface) {
      ++both;
      errors.push_back(std::abs(looked_up.distance_m - cast.distance_m));
      close += errors.back() < 0.01;
    }
  }
  std::sort(errors.begin(), errors.end());
  std::printf("cone table: %d of %d agree on a surface; |Δd| median %.4f m, 90th %.4f m, %.1f%% under 1 cm\n",
              agree_on_surface, n, errors[errors.size() / 2], errors[errors.size() * 9 / 10], 100.0 * close / both);
  EXPECT_GT(agree_on_surface, 0.98 * n);
  EXPECT_LT(errors[errors.size() / 2], 0.002);
  EXPECT_GT(close, 0.85 * both);
}

// A room of 12 m with `boxes` random pillars: walls near and far, many
// corners, more segments than any shipped world.
Map2D cluttered_room(int boxes) {
  Map2D map;
  map.add_rectangle({{0.0, 6.05}, {6.1, 0.05}, 0.0});
  map.add_rectangle({{0.0, -6.05}, {6.1, 0.05}, 0.0});
  map.add_rectangle({{6.05, 0.0}, {6.1, 0.05}, M_PI / 2.0});
  map.add_rectangle({{-6.05, 0.0}, {6.1, 0.05}, M_PI / 2.0});
  RandomStream random(4, "pillars");
  for (int i = 0; i < boxes; ++i) {
    map.add_rectangle({{11.0 * (random.uniform01() - 0.5), 11.0 * (random.uniform01() - 0.5)},
                       {0.05 + 0.2 * random.uniform01(), 0.05 + 0.2 * random.uniform01()},
                       M_PI * random.uniform01()});
  }
  return map;
}

TEST(SonarConeTable, CastingEachCellsCircleAtOnceBuildsTheSameTableAsARayAtATime) {
  // Every entry, read back through lookup() from a grid of poses off the
  // cells' centres and 40 headings: the same echo to the bit. The room of
  // 250 pillars has tiles past the circle's limit of segments near, which
  // are cast ray by ray, beside tiles that are not.
  for (const auto& [name, map] : {std::pair<const char*, std::shared_ptr<const Map2D>>{"office", office_map()},
                                  {"150 pillars", std::make_shared<const Map2D>(cluttered_room(150))},
                                  {"250 pillars", std::make_shared<const Map2D>(cluttered_room(250))}}) {
    SCOPED_TRACE(name);
    const FreeSpace space(*map, 0.1, 0.2);
    SonarConeTableSettings by_circle, by_ray;
    by_ray.ray_by_ray = true;
    const SonarConeTable table(*map, space, by_circle), reference(*map, space, by_ray);
    ASSERT_EQ(table.entry_count(), reference.entry_count());
    Eigen::Vector2d lo, hi;
    ASSERT_TRUE(map->bounds(&lo, &hi));
    long compared = 0, surfaces = 0;
    for (double y = lo.y(); y < hi.y(); y += 0.07) {
      for (double x = lo.x(); x < hi.x(); x += 0.07) {
        for (int h = 0; h < 40; ++h) {
          const double heading = -M_PI + h * (2.0 * M_PI / 40.0);
          BeamEcho a, b;
          const bool in_a = table.lookup(x, y, heading, std::cos(heading), std::sin(heading), &a);
          const bool in_b = reference.lookup(x, y, heading, std::cos(heading), std::sin(heading), &b);
          ASSERT_EQ(in_a, in_b) << x << ", " << y;
          if (!in_a) continue;
          ASSERT_EQ(a.surface, b.surface) << x << ", " << y << ", " << heading;
          ASSERT_EQ(a.distance_m, b.distance_m) << x << ", " << y << ", " << heading;
          ASSERT_EQ(a.incidence_rad, b.incidence_rad) << x << ", " << y << ", " << heading;
          ASSERT_EQ(a.normal_rad, b.normal_rad) << x << ", " << y << ", " << heading;
          ++compared;
          surfaces += a.surface;
        }
      }
    }
    EXPECT_GT(compared, 100000);
    EXPECT_GT(surfaces, compared / 2);
  }
}

TEST(SonarConeTable, OneTableIsSharedForTheSameWallsAndSettingsAndTheLastOnlyIsKept) {
  SonarConeTable::forget_shared();
  const Map2D room = square_room(), same_room = square_room();  // equal walls, another object
  const FreeSpace space(room, 0.1, 0.2), same_space(same_room, 0.1, 0.2);
  std::shared_ptr<const SonarConeTable> first = SonarConeTable::shared(room, space, SonarConeTableSettings{});
  EXPECT_EQ(SonarConeTable::shared(same_room, same_space, SonarConeTableSettings{}), first);
  // What the first table read back, to compare with one built anew.
  std::vector<BeamEcho> first_echoes;
  for (double x = -1.75; x < 1.8; x += 0.13) {
    for (double heading = -3.1; heading < 3.1; heading += 0.37) {
      BeamEcho echo;
      ASSERT_TRUE(first->lookup(x, 0.3 * x, heading, std::cos(heading), std::sin(heading), &echo));
      first_echoes.push_back(echo);
    }
  }
  // Nobody else holds it now: the cache alone keeps it, until other
  // settings, other walls or another free space come.
  const std::weak_ptr<const SonarConeTable> kept = first;
  first.reset();
  EXPECT_FALSE(kept.expired());
  SonarConeTableSettings wider;
  wider.heading_step_rad = 0.1;
  const auto other_settings = SonarConeTable::shared(room, space, wider);
  EXPECT_TRUE(kept.expired());
  EXPECT_EQ(other_settings->heading_count(), 63);
  Map2D moved = square_room();
  moved.add_rectangle({{0.5, 0.5}, {0.1, 0.1}, 0.0});
  const FreeSpace moved_space(moved, 0.1, 0.2);
  EXPECT_NE(SonarConeTable::shared(moved, moved_space, wider), other_settings);
  const FreeSpace coarser(room, 0.2, 0.2);
  const std::weak_ptr<const SonarConeTable> on_coarser = SonarConeTable::shared(room, coarser, SonarConeTableSettings{});
  EXPECT_FALSE(on_coarser.expired());
  SonarConeTable::forget_shared();
  EXPECT_TRUE(on_coarser.expired());
  // Built anew, it is the same table.
  const auto again = SonarConeTable::shared(room, space, SonarConeTableSettings{});
  std::size_t k = 0;
  for (double x = -1.75; x < 1.8; x += 0.13) {
    for (double heading = -3.1; heading < 3.1; heading += 0.37) {
      BeamEcho echo;
      ASSERT_TRUE(again->lookup(x, 0.3 * x, heading, std::cos(heading), std::sin(heading), &echo));
      EXPECT_EQ(echo.surface, first_echoes[k].surface);
      EXPECT_EQ(echo.distance_m, first_echoes[k].distance_m);
      EXPECT_EQ(echo.incidence_rad, first_echoes[k].incidence_rad);
      ++k;
    }
  }
}

TEST(MonteCarloLocalization, TwoFiltersOnOneMapShareTheirConeTable) {
  SonarConeTable::forget_shared();
  MclSettings settings;
  settings.global = true;
  SampledPoseSettings samples;
  samples.count = 100;
  const auto make = [&](const char* name) {
    return MonteCarloLocalization(name, DiffDriveGeometry{}, {1e-4, 1e-3, 1e-3}, {}, {0.0, 0.0, 0.0}, samples,
                                  RandomStream(1, name), std::make_shared<const Map2D>(square_room()),
                                  {{0.1, 0.0, 0.0}}, settings);
  };
  const MonteCarloLocalization a = make("a"), b = make("b");
  EXPECT_EQ(&a.cone_table(), &b.cone_table());
}

TEST(SonarLikelihoodRow, MatchesTheModelBetweenItsGridPointsAndAtEveryShare) {
  SonarModelParameters parameters;
  parameters.uniform_weight = 0.05;
  const SonarModel model(parameters);
  SonarLikelihoodRow row(model);
  const double limit = parameters.reflection_limit_rad;
  double sum_sq = 0.0;
  int count = 0;
  for (const double s : {0.4, 1.234, 2.5, 4.99, 5.0}) {
    row.set_reading(s);
    // d passes within a millimetre of each s: the model's step at d = s is kept.
    for (double d = 0.0; d < 5.0; d += 0.0137) {
      // Shares on the old nine levels and between them: the model is linear
      // in the share, and the row mixes its two ends exactly.
      for (const double share : {0.0, 0.07, 0.25, 0.37, 0.5, 0.61, 0.93, 1.0}) {
        const double phi = share * limit;
        const double error = row.log_likelihood(true, d, phi) - std::log(model.likelihood(s, d, phi));
        // (step/σ)²/8 = 0.014 nats for the normal part at 1 cm and σ = 3 cm,
        // up to four times that at the knee of its tail.
        ASSERT_LT(std::abs(error), 0.06) << "s " << s << " d " << d << " share " << share;
        sum_sq += error * error;
        ++count;
      }
    }
    for (const double share : {0.0, 0.37, 1.0}) {
      EXPECT_NEAR(row.log_likelihood(false, 0.0, share * limit), std::log(model.likelihood(s, INFINITY, share * limit)), 1e-12);
    }
  }
  EXPECT_LT(std::sqrt(sum_sq / count), 0.005);
}

TEST(SonarLikelihoodRow, AChunkAtOnceAndARowInPartsGiveTheSameValuesBitForBit) {
  // The filter weighs 64 echoes at a time from a row tabulated in parts on
  // its threads: mixed echoes (no surface, the cell of the step, every
  // share, d past the row) give each echo's own value, and a row set in 1,
  // 3 or 4 parts, in any order, is the same row.
  SonarModelParameters parameters;
  parameters.uniform_weight = 0.05;
  const SonarModel model(parameters);
  SonarLikelihoodRow whole(model), parts(model);
  RandomStream random(5, "row chunks");
  for (const double s : {0.7, 2.345, 5.0}) {
    whole.set_reading(s);
    for (const std::size_t count : {3u, 4u}) {
      for (std::size_t k = count; k-- > 0;) parts.set_reading(s, k, count);
      constexpr std::size_t kEchoes = 150;  // over two chunks and a part of one
      bool surface[kEchoes];
      double d[kEchoes], phi[kEchoes], at_once[kEchoes];
      for (std::size_t i = 0; i < kEchoes; ++i) {
        surface[i] = i % 5 != 0;
        d[i] = i % 7 == 0 ? s + 0.004 * random.uniform01() : 6.0 * random.uniform01();  // the step's cell, and past 5 m
        phi[i] = i % 3 == 0 ? 0.0 : 0.6 * random.uniform01();
      }
      parts.likelihoods(kEchoes, surface, d, phi, at_once);
      for (std::size_t i = 0; i < kEchoes; ++i) {
        ASSERT_EQ(at_once[i], whole.likelihood(surface[i], d[i], phi[i])) << "s " << s << " echo " << i;
      }
    }
  }
}

TEST(SonarLikelihoodRow, WhereTheModelGivesNoChanceTheRowGivesZeroNotNaN) {
  // No uniform share and no false positives: off axis, nothing can come
  // before the surface, so a reading nearer than d has probability 0 (the
  // row keeps a floor for log 0, never −∞, whose products would be NaN).
  SonarModelParameters parameters;
  parameters.uniform_weight = 0.0;
  parameters.false_positive_rate_per_m = 0.0;
  const SonarModel model(parameters);
  SonarLikelihoodRow row(model);
  row.set_reading(1.0);
  for (const double d : {1.5, 2.0, 2.0137, 4.9}) {
    EXPECT_EQ(model.likelihood(1.0, d, parameters.reflection_limit_rad), 0.0);
    EXPECT_EQ(row.likelihood(true, d, parameters.reflection_limit_rad), 0.0) << d;
    const double half = row.likelihood(true, d, 0.5 * parameters.reflection_limit_rad);
    EXPECT_FALSE(std::isnan(half));
    EXPECT_NEAR(half, 0.5 * model.likelihood(1.0, d, 0.0), 1e-12) << d;
  }
}

TEST(SonarLikelihoodRow, KeepsTheStepOnItsGridReachesPastTheMaxRangeAndNeverLosesAChance) {
  // Every reading on the row's 1 cm grid (where s·100 rounds either way:
  // 0.29 lies at 28.999... steps), a few between, and surfaces from 0 to
  // 0.4 m past the max range (the cone table returns up to 5.02 m), close
  // to each side of d = s; invented variants with no uniform share (where
  // a normal echo 40σ away underflows the linear model), a minimum range and
  // a broad echo. The row holds 0.06 nats of the model's own logs wherever
  // the chance is one a double holds, and gives exactly 0 where there is none.
  std::vector<SonarModelParameters> variants(4);
  variants[1].uniform_weight = 0.0;
  variants[2].uniform_weight = 0.0, variants[2].false_positive_rate_per_m = 0.0, variants[2].min_range_m = 0.15;
  variants[3].range_sigma_m = 0.1, variants[3].uniform_weight = 0.01;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const SonarModel model(variants[v]);
    SonarLikelihoodRow row(model, 0.01, 0);
    const double limit = variants[v].reflection_limit_rad;
    double worst = 0.0;
    std::vector<double> readings;
    for (int k = 1; k < 500; ++k) readings.push_back(k * 0.01);
    for (const double s : {0.123456, 2.71828, 4.999999}) readings.push_back(s);
    for (const double s : readings) {
      row.set_reading(s);
      std::vector<double> surfaces;
      for (double d = 0.0; d < 5.4; d += 0.0173) surfaces.push_back(d);
      for (const double offset : {1e-12, 1e-6, 2e-3}) surfaces.push_back(s + offset), surfaces.push_back(s - offset);
      surfaces.push_back(s), surfaces.push_back(std::nextafter(s, 10.0));
      for (const double d : surfaces) {
        for (const double share : {0.0, 0.5, 1.0}) {
          // The model's log in log space, mixed: the linear form loses
          // digits in subnormals that the row's logs keep.
          double log_on = 0.0, log_off = 0.0;
          model.log_likelihood_ends(s, d, &log_on, &log_off);
          const double most = std::max(log_on, log_off);
          const double expected = share == 0.0 ? log_on
                                  : share == 1.0 || most == -INFINITY
                                      ? (share == 1.0 ? log_off : most)
                                      : std::log(0.5) + most + std::log1p(std::exp(std::min(log_on, log_off) - most));
          const double got = row.likelihood(true, d, share * limit);
          if (expected == -INFINITY) {  // no chance
            ASSERT_EQ(got, 0.0) << "variant " << v << " s " << s << " d " << d << " share " << share;
            continue;
          }
          if (d > variants[v].max_range_m + 10.0 * variants[v].range_sigma_m) {
            // Past the row's end it takes the last value: the model moves by
            // the normal's tail beyond 10σ, no more.
            ASSERT_LT(std::abs(got - std::exp(expected)), 1e-12 * std::exp(expected) + 1e-20) << "variant " << v << " s " << s << " d " << d;
            continue;
          }
          if (expected < -700.0) {  // less than a double holds
            ASSERT_LT(got, 1e-300) << "variant " << v << " s " << s << " d " << d << " share " << share;
            continue;
          }
          ASSERT_GT(got, 0.0) << "variant " << v << " s " << s << " d " << d << " share " << share;
          const double error = std::abs(std::log(got) - expected);
          ASSERT_LT(error, 0.06) << "variant " << v << " s " << s << " d " << d << " share " << share;
          worst = std::max(worst, error);
        }
      }
    }
    std::printf("likelihood row, variant %zu: worst error %.4f nats over %zu readings\n", v, worst, readings.size());
  }
}

TEST(SonarLikelihoodRow, ItsErrorOverRealisticReadingsIsThousandthsOfANat) {
  // What a filter meets in the office: (d, φ) of cones cast from random free
  // poses, readings drawn from the filter's own broadened model there. The
  // row against the model, in nats: mean 0.0002, 99th percentile 0.0012,
  // largest 0.0019 on this seed (the docs quote them; nearest-level shares
  // and a step at d = s blended over its cell gave about 0.04, 0.27 and
  // 2.35); bounded here at a few times that.
  SonarModelParameters parameters;
  parameters.range_sigma_m = 0.1;
  parameters.uniform_weight = 0.2;
  const SonarModel model(parameters);
  SonarLikelihoodRow row(model);
  const FreeSpace space(*office_map(), 0.1, 0.2);
  const SonarConeTable table(*office_map(), space, SonarConeTableSettings{});
  RandomStream random(17, "realistic");
  std::vector<double> errors;
  for (int k = 0; k < 4000; ++k) {
    const Pose2 pose = space.sample_pose(random);
    const BeamEcho echo = table.cast(pose.x_m, pose.y_m, pose.theta_rad);
    const double d = echo.surface ? echo.distance_m : INFINITY;
    const double s = model.sample(echo.surface ? d : 1e9, echo.incidence_rad, random);
    row.set_reading(s);
    errors.push_back(std::abs(row.log_likelihood(echo.surface, echo.distance_m, echo.incidence_rad) -
                              std::log(model.likelihood(s, d, echo.incidence_rad))));
  }
  std::sort(errors.begin(), errors.end());
  double mean = 0.0;
  for (double e : errors) mean += e / static_cast<double>(errors.size());
  const double p99 = errors[errors.size() * 99 / 100];
  std::printf("likelihood row over %zu realistic readings: mean %.4f, 99th percentile %.4f, max %.4f nats\n",
              errors.size(), mean, p99, errors.back());
  EXPECT_LT(mean, 0.001);
  EXPECT_LT(p99, 0.005);
  EXPECT_LT(errors.back(), 0.01);
}


// A 6 m × 4 m room (inner faces at x = ±3, y = ±2) with a cabinet in its
// north-east corner and a pillar west of the middle: no two poses see the same.
std::shared_ptr<const Map2D> room_with_cabinet() {
  auto map = std::make_shared<Map2D>();
  map->add_rectangle({{0.0, 2.05}, {3.1, 0.05}, 0.0});
  map->add_rectangle({{0.0, -2.05}, {3.1, 0.05}, 0.0});
  map->add_rectangle({{3.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  map->add_rectangle({{-3.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  map->add_rectangle({{2.4, 1.5}, {0.6, 0.5}, 0.0});
  map->add_rectangle({{-0.8, 0.9}, {0.2, 0.2}, 0.0});
  return map;
}

// Sixteen sonars round a 0.2 m ring, facing out.
std::vector<Pose2> sonar_ring() {
  std::vector<Pose2> ring;
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8.0;
    ring.push_back({0.2 * std::cos(a), 0.2 * std::sin(a), a});
  }
  return ring;
}

// Readings of a robot standing at `truth`, drawn from the sonar model's own
// story (σ = 3 cm, no uniform share) through the exactly cast cone.
class StandingRobot {
 public:
  StandingRobot(std::shared_ptr<const Map2D> map, std::uint64_t seed)
      : space_(*map, 0.1, 0.2),
        cones_(*map, space_, SonarConeTableSettings{}),
        model_([] {
          SonarModelParameters p;
          p.uniform_weight = 0.0;
          return p;
        }()),
        random_(seed, "standing robot") {}
  SonarReading fire(const Pose2& truth, int transducer, double t_s) {
    const Pose2 sonar = truth.compose(sonar_ring()[static_cast<std::size_t>(transducer)]);
    const BeamEcho echo = cones_.cast(sonar.x_m, sonar.y_m, sonar.theta_rad);
    const double d = echo.surface ? echo.distance_m : INFINITY;
    const double s = model_.sample(d, echo.surface ? echo.incidence_rad : 0.0, random_);
    return {t_s, transducer, s, s >= model_.parameters().max_range_m};
  }

 private:
  FreeSpace space_;
  SonarConeTable cones_;
  SonarModel model_;
  RandomStream random_;
};

MclSettings broadened_settings() {
  MclSettings settings;
  settings.sonar_model.range_sigma_m = 0.1;
  settings.sonar_model.uniform_weight = 0.2;
  return settings;
}

MonteCarloLocalization make_filter(std::shared_ptr<const Map2D> map, const Pose2& start, std::size_t count,
                                   const MclSettings& settings, std::uint64_t seed) {
  SampledPoseSettings samples;
  samples.count = count;
  return MonteCarloLocalization("mcl", DiffDriveGeometry{}, OdometryErrorModel{1e-4, 1e-3, 1e-3}, OdometryCorrection{},
                                start, samples, RandomStream(seed, "mcl"), std::move(map), sonar_ring(), settings);
}

bool within(const Pose2& estimate, const Pose2& truth, double metres, double radians) {
  return estimate.distance_to(truth) < metres && std::abs(wrap_angle(estimate.theta_rad - truth.theta_rad)) < radians;
}

TEST(MonteCarloLocalization, GlobalLocalizationFindsAStandingRobot) {
  // 3000 samples over the room's free space, thirty turns of the ring: each
  // of ten seeds ends within 0.1 m and 0.1 rad of the robot.
  const auto map = room_with_cabinet();
  const Pose2 truth{-1.2, 0.6, 2.0};
  MclSettings settings = broadened_settings();
  settings.global = true;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    MonteCarloLocalization filter = make_filter(map, {}, 3000, settings, seed);
    StandingRobot robot(map, seed);
    for (int k = 0; k < 480; ++k) filter.on_sonar(robot.fire(truth, k % 16, 0.04 * k));
    const Pose2 estimate = filter.pose_map_base();
    EXPECT_TRUE(within(estimate, truth, 0.1, 0.1))
        << "seed " << seed << ": (" << estimate.x_m << ", " << estimate.y_m << ", " << estimate.theta_rad << ")";
    EXPECT_EQ(filter.counts().underflows, 0);
  }
}

TEST(MonteCarloLocalization, TheConsistencyTestNoticesAKidnappingAndTheFilterRecovers) {
  // Tracked at A for ten turns of the ring, then (unseen by the filter)
  // standing at B across the room for twenty more: nine seeds of ten, or
  // more, end within 0.1 m and 0.1 rad of B. (A standing robot's heading
  // settles 0.05-0.07 rad off here; 0.01-0.05 with every cone cast exactly.)
  const auto map = room_with_cabinet();
  const Pose2 a{-1.5, -1.0, 0.0}, b{1.0, -0.8, 2.5};
  MclSettings settings = broadened_settings();
  settings.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
  int recovered = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    MonteCarloLocalization filter = make_filter(map, a, 3000, settings, seed);
    StandingRobot robot(map, seed);
    int k = 0;
    for (; k < 160; ++k) filter.on_sonar(robot.fire(a, k % 16, 0.04 * k));
    ASSERT_TRUE(within(filter.pose_map_base(), a, 0.1, 0.1)) << "seed " << seed;
    EXPECT_EQ(filter.counts().injections, 0) << "a false alarm while the robot stood where the filter thought, seed " << seed;
    for (; k < 960; ++k) filter.on_sonar(robot.fire(b, k % 16, 0.04 * k));
    EXPECT_GE(filter.counts().injections, 1) << "seed " << seed;
    ASSERT_FALSE(filter.events().empty());
    EXPECT_NE(filter.events().front().what.find("recovery"), std::string::npos);
    recovered += within(filter.pose_map_base(), b, 0.1, 0.1);
    const Pose2 p = filter.pose_map_base();
    std::printf("seed %d: recovered to (%.3f, %.3f, %.3f) after %d injection(s)\n", static_cast<int>(seed), p.x_m, p.y_m,
                p.theta_rad, filter.counts().injections);
  }
  EXPECT_GE(recovered, 9);
}

TEST(MonteCarloLocalization, EveryWeightUnderflowingResetsTheWeightsAndSaysSo) {
  // No false positives and no uniform share: a 1 cm reading, with every
  // surface a metre or more away, has probability zero at every sample.
  MclSettings settings;
  settings.sonar_model.false_positive_rate_per_m = 0.0;
  settings.sonar_model.uniform_weight = 0.0;
  MonteCarloLocalization filter = make_filter(room_with_cabinet(), {-1.0, 0.0, 0.0}, 200, settings, 1);
  filter.on_sonar({0.0, 0, 0.01, false});
  EXPECT_EQ(filter.counts().underflows, 1);
  ASSERT_EQ(filter.events().size(), 1u);
  EXPECT_NE(filter.events()[0].what.find("underflowed"), std::string::npos);
  for (double w : filter.sample_set()->weights()) ASSERT_DOUBLE_EQ(w, 1.0 / 200.0);
  EXPECT_TRUE(std::isfinite(filter.pose_map_base().x_m));
}

TEST(MonteCarloLocalization, ARobotOutsideTheMapHasNoPossiblePoseAndStaysFinite) {
  // Every sample's sonars lie outside the room: each reading underflows.
  MonteCarloLocalization filter = make_filter(room_with_cabinet(), {10.0, 10.0, 0.0}, 200, MclSettings{}, 1);
  for (int k = 0; k < 16; ++k) filter.on_sonar({0.04 * k, k, 1.0, false});
  EXPECT_EQ(filter.counts().underflows, 16);
  EXPECT_NEAR(filter.pose_map_base().x_m, 10.0, 1e-9);
  EXPECT_TRUE(filter.covariance_map()->allFinite());
}

TEST(MonteCarloLocalization, BadReadingsAreRejectedAndCounted) {
  MclSettings settings;
  settings.sonar_model.min_range_m = 0.15;
  MonteCarloLocalization filter = make_filter(room_with_cabinet(), {-1.0, 0.0, 0.0}, 200, settings, 1);
  filter.on_sonar({0.0, 0, std::nan(""), false});
  filter.on_sonar({0.04, 1, -0.5, false});
  filter.on_sonar({0.08, 16, 1.0, false});  // no transducer 16
  filter.on_sonar({0.12, 2, INFINITY, false});
  filter.on_sonar({0.16, 3, 0.0, false});
  filter.on_sonar({0.20, 4, 0.1, false});  // inside the minimum range
  EXPECT_EQ(filter.counts().rejected_readings, 6);
  ASSERT_EQ(filter.events().size(), 2u);  // the first, then the count
  EXPECT_NE(filter.events()[1].what.find("6 sonar readings rejected"), std::string::npos);
  for (double w : filter.sample_set()->weights()) ASSERT_DOUBLE_EQ(w, 1.0 / 200.0);
}

TEST(MonteCarloLocalization, ItsSetIsBitIdenticalForAnyThreadCountAndPrefetchOrNot) {
  // 10,000 samples over the office (ten blocks), 160 readings with
  // resamplings between, while the odometry turns the set and moves it on
  // (the motion model's and the roughening's draws, a stream a block), and
  // the estimate asked after every reading: every thread count, and the
  // update without its prefetching, give the same poses, weights and
  // estimates bit for bit (each block writes its own samples and sums,
  // which are added in block order).
  MclSettings settings = broadened_settings();
  settings.global = true;
  std::vector<Pose2> poses, estimates;
  std::vector<double> weights;
  for (const auto& [threads, prefetch] : std::vector<std::pair<int, bool>>{{1, true}, {2, true}, {3, true}, {8, true}, {1, false}}) {
    settings.threads = threads;
    settings.prefetch = prefetch;
    MonteCarloLocalization filter = make_filter(office_map(), {}, 10000, settings, 4);
    StandingRobot robot(office_map(), 4);
    std::vector<Pose2> estimated;
    for (int k = 0; k < 160; ++k) {
      filter.on_encoder({0.04 * k, 1200 * k, 1500 * k});  // 1.7 m and 1.1 rad in all, a move every 5 readings
      filter.on_sonar(robot.fire({-4.0, 0.2, 0.3}, k % 16, 0.04 * k));
      estimated.push_back(filter.pose_map_base());
      const Eigen::Matrix3d covariance = *filter.covariance_map();
      estimated.push_back({covariance(0, 0), covariance(1, 1), covariance(2, 2) + covariance(0, 2)});
    }
    if (poses.empty()) {
      poses = filter.sample_set()->poses();
      weights = filter.sample_set()->weights();
      estimates = estimated;
      EXPECT_GT(estimated.front().distance_to(estimated[2 * 159]), 0.5);  // the odometry did move it
      continue;
    }
    for (std::size_t i = 0; i < estimates.size(); ++i) {
      const Pose2& e = estimated[i];
      ASSERT_TRUE(e.x_m == estimates[i].x_m && e.y_m == estimates[i].y_m && e.theta_rad == estimates[i].theta_rad)
          << threads << " " << i;
    }
    ASSERT_EQ(filter.sample_set()->size(), poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Pose2& p = filter.sample_set()->poses()[i];
      ASSERT_TRUE(p.x_m == poses[i].x_m && p.y_m == poses[i].y_m && p.theta_rad == poses[i].theta_rad) << threads << " " << i;
      ASSERT_EQ(filter.sample_set()->weights()[i], weights[i]) << threads << " " << i;
    }
  }
}

TEST(ConsistencyMonitor, ItsCalibrationIsRememberedAsTheSameValueAndRedoneForOtherBounds) {
  ConsistencyMonitor::forget_calibrations();
  ConsistencyMonitorSettings settings;
  const ConsistencyMonitor first(settings), remembered(settings);
  ConsistencyMonitor::forget_calibrations();
  const ConsistencyMonitor redone(settings);
  EXPECT_EQ(remembered.alarms_per_hour(), first.alarms_per_hour());
  EXPECT_EQ(redone.alarms_per_hour(), first.alarms_per_hour());
  EXPECT_GT(first.alarms_per_hour(), 0.0);
  settings.z += 0.5;  // a stricter bound: fewer alarms, not the remembered rate
  EXPECT_LT(ConsistencyMonitor(settings).alarms_per_hour(), first.alarms_per_hour());
  settings.z -= 0.5;
  settings.slow_window_readings *= 2.0;
  EXPECT_NE(ConsistencyMonitor(settings).alarms_per_hour(), first.alarms_per_hour());
}

TEST(ConsistencyMonitor, ConfirmedFalseAlarmsComeAtTheRateStatedPerHour) {
  // 100 hours of readings at 25 a second from a right belief (standardized
  // deviations N(0, 1), another seed than the calibration's): the first
  // stage alarms at the rate the monitor measured for itself, and the
  // re-test lets through the 1 an hour allowed. Bounds: 10% on the alarms
  // (about 2100, so 4.5 standard deviations), the 99.9% Poisson interval of
  // the stated 100 on the confirmed.
  ConsistencyMonitorSettings settings;
  settings.false_alarms_per_hour = 1.0;
  ConsistencyMonitor monitor(settings);
  const double hours = 100.0;
  const auto readings = static_cast<long>(hours * 3600.0 * settings.readings_per_second);
  RandomStream random(21, "false alarms");
  int alarms = 0, confirmed = 0;
  for (long k = 0; k < readings; ++k) {
    const ConsistencyMonitor::Verdict verdict = monitor.add(random.normal(0.0, 1.0), 1.0);
    alarms += verdict == ConsistencyMonitor::Verdict::kAlarm;
    confirmed += verdict == ConsistencyMonitor::Verdict::kConfirmed;
  }
  std::printf("consistency test over %.0f h: %d alarms (measured rate %.0f), %d confirmed (stated %.0f)\n", hours, alarms,
              monitor.alarms_per_hour() * hours, confirmed, settings.false_alarms_per_hour * hours);
  EXPECT_NEAR(alarms, monitor.alarms_per_hour() * hours, 0.1 * monitor.alarms_per_hour() * hours);
  EXPECT_LE(confirmed, 135);  // Poisson(100): P(X > 135) < 0.0005
  EXPECT_GE(confirmed, 69);   // and P(X < 69) < 0.0005
}

TEST(ConsistencyMonitor, AKidnappingIsConfirmedWithinTwoWindowsAndAsksForAShareByItsEvidence) {
  ConsistencyMonitor monitor{ConsistencyMonitorSettings{}};
  RandomStream random(22, "kidnapped");
  for (int k = 0; k < 200; ++k) ASSERT_EQ(monitor.add(random.normal(0.0, 1.0), 1.0), ConsistencyMonitor::Verdict::kQuiet);
  // Readings 1.5 σ worse than expected, σ = 1 nat: an alarm, then confirmed
  // on the next 32; the share asked is 1 − e^(−1.5) = 0.78 (clipping aside).
  int confirmed_after = -1;
  for (int k = 0; k < 64 && confirmed_after < 0; ++k) {
    if (monitor.add(random.normal(-1.5, 1.0), 1.0) == ConsistencyMonitor::Verdict::kConfirmed) confirmed_after = k;
  }
  EXPECT_GE(confirmed_after, 32);
  EXPECT_LT(confirmed_after, 64);
  EXPECT_NEAR(monitor.evidence(), 1.0 - std::exp(-1.5), 0.08);
  // A fifth of a standard deviation worse (a few sonars out of place): the
  // fast memory stays about quiet, the slow one alarms and its 512 fresh
  // readings confirm it (z about −4.5), asking for a share of 1 − e^(−0.2) =
  // 0.18 (the mean of 512 readings: ±0.044 a standard deviation; 3.4 of them allowed).
  ConsistencyMonitor slow{ConsistencyMonitorSettings{}};
  for (int k = 0; k < 200; ++k) slow.add(random.normal(0.0, 1.0), 1.0);
  int confirmed_at = -1;
  for (int k = 0; k < 3000 && confirmed_at < 0; ++k) {
    if (slow.add(random.normal(-0.2, 1.0), 1.0) == ConsistencyMonitor::Verdict::kConfirmed) confirmed_at = k;
  }
  EXPECT_GT(confirmed_at, 512);
  EXPECT_LT(confirmed_at, 2000);
  EXPECT_NEAR(slow.evidence(), 1.0 - std::exp(-0.2), 0.15);
}

TEST(Kld, TheSampleCountIsWilsonHilfertysChiSquareQuantile) {
  // (k−1)/(2ε)·χ²(k−1, 1−δ), through the approximation: for k = 100,
  // ε = 0.05, δ = 0.01, χ²(99, 0.99) = 134.642 gives 1346.4.
  EXPECT_NEAR(kld_sample_count(100, 0.05, 0.01), 1346.4, 0.5);
  EXPECT_EQ(kld_sample_count(1, 0.05, 0.01), 0.0);
  // nav2's slip (0.99 as z itself, about δ = 0.16) asks for 15% fewer here.
  EXPECT_LT(kld_sample_count(100, 0.05, 1.0 - normal_cdf(0.99)), 0.87 * kld_sample_count(100, 0.05, 0.01));
}

TEST(Kld, TheCountFallsAsTheSetConvergesAndGrowsWhenARecoverySpreadsIt) {
  const auto map = room_with_cabinet();
  MclSettings settings = broadened_settings();
  settings.global = true;
  settings.kld.enabled = true;
  settings.kld.min_count = 200;
  settings.kld.max_count = 5000;
  settings.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
  settings.recovery_injected_share = 1.0;
  MonteCarloLocalization filter = make_filter(map, {}, 5000, settings, 3);
  StandingRobot robot(map, 3);
  const Pose2 a{-1.2, 0.6, 2.0}, b{1.0, -0.8, -0.5};
  std::size_t smallest = filter.sample_set()->size();
  int k = 0;
  for (; k < 480; ++k) {
    filter.on_sonar(robot.fire(a, k % 16, 0.04 * k));
    smallest = std::min(smallest, filter.sample_set()->size());
  }
  EXPECT_TRUE(within(filter.pose_map_base(), a, 0.1, 0.1));
  EXPECT_LT(smallest, 1000u);  // converged: a few bins, a few hundred samples
  const std::size_t converged = filter.sample_set()->size();
  // Carried to b: the recovery refills the set, and spread over many bins it stays large a while.
  std::size_t largest = 0;
  for (; k < 1440; ++k) {
    filter.on_sonar(robot.fire(b, k % 16, 0.04 * k));
    largest = std::max(largest, filter.sample_set()->size());
  }
  std::printf("kld: %zu samples converged at a, at most %zu after the carry, %zu at the end\n", converged, largest,
              filter.sample_set()->size());
  EXPECT_GE(filter.counts().injections, 1);
  EXPECT_GT(largest, 4 * converged);
  EXPECT_TRUE(within(filter.pose_map_base(), b, 0.1, 0.1));
  EXPECT_LT(filter.sample_set()->size(), largest / 2);
}

TEST(SampleClusters, ABimodalSetsHeaviestClusterIsOnAModeWhereItsMeanIsNot) {
  // 600 samples about A, 400 about B (θ on both sides of ±π): two clusters,
  // the heavier A's, with A's mean; the set's mean lies between them.
  SampleSet set;
  RandomStream random(8, "bimodal");
  std::vector<Pose2> poses;
  for (int i = 0; i < 1000; ++i) {
    const bool at_a = i % 5 < 3;
    const Pose2 centre = at_a ? Pose2{1.0, 1.0, 0.2} : Pose2{-1.0, -1.0, M_PI};
    poses.push_back({centre.x_m + random.normal(0.0, 0.05), centre.y_m + random.normal(0.0, 0.05),
                     wrap_angle(centre.theta_rad + random.normal(0.0, 0.05))});
  }
  set = SampleSet(poses);
  const std::vector<SampleCluster> clusters = cluster_samples(set, PoseBins{});
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].weight, 0.6, 1e-12);
  EXPECT_EQ(clusters[0].samples, 600u);
  EXPECT_NEAR(clusters[0].mean.x_m, 1.0, 0.01);
  EXPECT_NEAR(clusters[0].mean.theta_rad, 0.2, 0.01);
  EXPECT_NEAR(std::abs(clusters[1].mean.theta_rad), M_PI, 0.01);
  EXPECT_NEAR(std::sqrt(clusters[0].covariance(0, 0)), 0.05, 0.005);
  EXPECT_NEAR(set.mean().x_m, 0.2, 0.01);
}

TEST(MonteCarloLocalization, InASymmetricRoomTheHeaviestClusterIsOnTheRobotAndTheMeanIsNot) {
  // A bare 6 m × 4 m room looks the same turned half round; a 6 cm deep
  // panel on the east half of the north wall is the only difference. A
  // robot standing below it, ten turns of the ring: the set keeps the
  // robot's pose and its mirror image, the robot's mostly heavier (its north
  // sonars read 6 cm short, about 0.18 nats a reading under the filter's σ
  // of 0.1 m). Where the mirror keeps over 5% of the weight, the weighted
  // mean lies between the two, off the robot by more than the 0.15 m that
  // counts as on it (5% of the modes' 3.5 m apart is 0.17 m). The heaviest
  // cluster is on the robot or its mirror in every seed, on the robot in 47
  // of seeds 1-60 (78%). The test asks, of seeds 1-30, for 20 on the robot
  // (were the panel no evidence, a coin toss between the two would give 20
  // with probability 4.9%; at 78%, 93%; these give 23) and for the mean
  // off the robot in every seed the mirror keeps over 5% (19 here).
  auto room = std::make_shared<Map2D>();
  room->add_rectangle({{0.0, 2.05}, {3.1, 0.05}, 0.0});
  room->add_rectangle({{0.0, -2.05}, {3.1, 0.05}, 0.0});
  room->add_rectangle({{3.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  room->add_rectangle({{-3.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  room->add_rectangle({{1.5, 1.97}, {1.0, 0.03}, 0.0});
  const std::shared_ptr<const Map2D> map = room;
  const Pose2 truth{1.5, 0.9, 0.3}, mirror{-1.5, -0.9, wrap_angle(0.3 + M_PI)};
  int on_robot = 0, bimodal = 0, mean_off = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    MclSettings settings = broadened_settings();
    settings.global = true;
    settings.roughening = 0.1;  // a kernel a fraction of the modes' distance wide blurs the panel away
    SampledPoseSettings samples;
    samples.count = 4000;
    samples.estimate = SampledPoseSettings::Estimate::kHeaviestCluster;
    MonteCarloLocalization filter("mcl", DiffDriveGeometry{}, OdometryErrorModel{1e-4, 1e-3, 1e-3}, OdometryCorrection{},
                                  {}, samples, RandomStream(seed, "mcl"), map, sonar_ring(), settings);
    StandingRobot robot(map, seed);
    for (int k = 0; k < 160; ++k) filter.on_sonar(robot.fire(truth, k % 16, 0.04 * k));
    const Pose2 pose = filter.pose_map_base(), mean = filter.sample_set()->mean();
    const ClusterSummary summary = *filter.cluster_summary();
    std::printf("seed %llu: heaviest of %zu clusters holds %.2f at (%.2f, %.2f, %.2f); the mean (%.2f, %.2f)\n",
                static_cast<unsigned long long>(seed), summary.clusters, summary.chosen_weight, pose.x_m, pose.y_m,
                pose.theta_rad, mean.x_m, mean.y_m);
    EXPECT_TRUE(within(pose, truth, 0.15, 0.15) || within(pose, mirror, 0.15, 0.15)) << seed;
    on_robot += within(pose, truth, 0.15, 0.15);
    if (summary.chosen_weight < 0.95) {
      ++bimodal;
      mean_off += mean.distance_to(truth) > 0.15;
    }
  }
  EXPECT_GE(on_robot, 20);
  EXPECT_GE(bimodal, 10);
  EXPECT_EQ(mean_off, bimodal);
}

TEST(MonteCarloLocalization, AMaxRangeReadingIsEvidenceNotAFault) {
  // No echo (the maximum range) is what the model's max-range mass explains:
  // it reweights the set, is not rejected, and leaves everything finite.
  MclSettings settings;
  settings.resample_ess_fraction = 0.0;  // keep the weights to look at
  settings.global = true;                // samples all over the room, which the reading tells apart
  MonteCarloLocalization filter = make_filter(room_with_cabinet(), {-1.0, 0.0, 0.0}, 200, settings, 1);
  const double max_range_m = settings.sonar_model.max_range_m;
  for (int k = 0; k < 16; ++k) filter.on_sonar({0.04 * k, k, max_range_m, true});
  EXPECT_EQ(filter.counts().rejected_readings, 0);
  EXPECT_EQ(filter.counts().underflows, 0);
  const std::vector<double>& weights = filter.sample_set()->weights();
  EXPECT_NE(*std::min_element(weights.begin(), weights.end()), *std::max_element(weights.begin(), weights.end()));
  double sum = 0.0;
  for (double w : weights) {
    ASSERT_TRUE(std::isfinite(w));
    sum += w;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_TRUE(filter.covariance_map()->allFinite());
}

TEST(SonarLikelihoodRow, ItsMomentsAreThoseOfTheModelsOwnReadings) {
  // Readings drawn from the model at (d, φ): their mean log-likelihood and its
  // variance match the tabulated moments within 4 standard errors.
  SonarModelParameters parameters;
  parameters.uniform_weight = 0.05;
  const SonarModel model(parameters);
  const SonarLikelihoodRow row(model);
  RandomStream random(11, "moments");
  for (const auto& [d, phi] : std::vector<std::pair<double, double>>{{0.8, 0.0}, {2.5, 0.1}, {3.0, 0.5}}) {
    const int n = 20000;
    double sum = 0.0, sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      const double l = std::log(model.likelihood(model.sample(d, phi, random), d, phi));
      sum += l, sum_sq += l * l;
    }
    const double mean = sum / n, variance = sum_sq / n - mean * mean;
    const LogLikelihoodMoments tabulated = row.moments(true, d, phi);
    EXPECT_NEAR(tabulated.mean, mean, 4.0 * std::sqrt(variance / n)) << d << " " << phi;
    EXPECT_NEAR(tabulated.variance, variance, 0.1 * variance) << d << " " << phi;
  }
}

}  // namespace
}  // namespace driftlab
