// Global localization's pieces: the free space samples start from, the
// precomputed sonar cone table, the tabulated reading likelihood, and the
// filter finding, tracking and recovering the robot.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/free_space.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/random_stream.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "sim/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

std::shared_ptr<const Map2D> office_map() {
  static const auto map = std::make_shared<const Map2D>(build_map(load_world(testing::source_path("worlds/office.yaml"))));
  return map;
}

// A 4 m × 4 m room inside 0.1 m walls: inner faces at x, y = ±2.
Map2D square_room() {
  Map2D map;
  map.add_rectangle({{0.0, 2.05}, {2.1, 0.05}, 0.0});
  map.add_rectangle({{0.0, -2.05}, {2.1, 0.05}, 0.0});
  map.add_rectangle({{2.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  map.add_rectangle({{-2.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  return map;
}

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
  const auto space = std::make_shared<const FreeSpace>(*map, 0.1, 0.2);  // MclSettings' cells
  const SonarConeTable table(map, space, SonarConeTableSettings{});
  RandomStream random(9, "cone table");
  int both = 0, close = 0, agree_on_surface = 0;
  const int n = 20000;
  std::vector<double> errors;
  for (int i = 0; i < n; ++i) {
    const Pose2 p = space->sample_pose(random);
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

TEST(SonarLikelihoodRow, MatchesTheModelBetweenItsGridPoints) {
  SonarModelParameters parameters;
  parameters.uniform_weight = 0.05;
  const SonarModel model(parameters);
  SonarLikelihoodRow row(model);
  const double limit = parameters.reflection_limit_rad;
  double sum_sq = 0.0;
  int count = 0;
  for (const double s : {0.4, 1.234, 2.5, 4.99, 5.0}) {
    row.set_reading(s);
    for (double d = 0.0; d < 5.0; d += 0.0137) {
      for (const double share : {0.0, 0.25, 1.0}) {
        const double phi = share * limit;
        // Off axis the model steps at d = s; within a grid step of it the row blends the two sides.
        if (share > 0.0 && std::abs(d - s) < 0.01) continue;
        const double error = row.log_likelihood(true, d, phi) - std::log(model.likelihood(s, d, phi));
        // (step/σ)²/8 = 0.014 nats for the normal part at 1 cm and σ = 3 cm,
        // up to four times that at the knee of its tail.
        ASSERT_LT(std::abs(error), 0.06) << "s " << s << " d " << d << " share " << share;
        sum_sq += error * error;
        ++count;
      }
    }
    EXPECT_NEAR(row.log_likelihood(false, 0.0, 0.0), std::log(model.likelihood(s, INFINITY, 0.0)), 1e-12);
  }
  EXPECT_LT(std::sqrt(sum_sq / count), 0.005);
}

}  // namespace
}  // namespace driftlab
