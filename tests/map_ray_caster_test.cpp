// SPDX-License-Identifier: Apache-2.0
#include "estimators/map_ray_caster.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "sim/model/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::square_room;

TEST(MapRayCaster, DistanceAndIncidenceToAWall) {
  const MapRayCaster caster(square_room());
  RayHit hit = caster.cast({0.5, 0.0}, 0.0, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance_m, 1.5, 1e-12);
  EXPECT_NEAR(hit.incidence_rad, 0.0, 1e-7);
  EXPECT_NEAR(std::abs(hit.normal_rad), M_PI, 1e-9);  // the east wall's inner face looks west, back at the ray
  hit = caster.cast({0.0, 0.5}, -M_PI / 2.0 + 0.3, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.normal_rad, M_PI / 2.0, 1e-9);  // the south wall's inner face looks north
  hit = caster.cast({0.0, 0.0}, M_PI / 6.0, 10.0);  // 30° off the east wall's normal
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance_m, 2.0 / std::cos(M_PI / 6.0), 1e-12);
  EXPECT_NEAR(hit.incidence_rad, M_PI / 6.0, 1e-9);
  hit = caster.cast({0.0, 0.0}, M_PI, 1.0);  // the west wall is 2 m away: out of range
  EXPECT_FALSE(hit.hit);
  EXPECT_DOUBLE_EQ(hit.distance_m, 1.0);
  hit = caster.cast({-5.0, 0.3}, 0.0, 10.0);  // from outside the map: the west wall's outer face
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance_m, 5.0 - 2.1, 1e-12);
}

TEST(MapRayCaster, TheGridWalkAgreesWithTestingEverySegment) {
  // 20,000 random rays in the office: same hit, distance and incidence.
  const WorldDescription world = load_world(driftlab::testing::source_path("worlds/office.yaml"));
  const Map2D map = build_map(world);
  const MapRayCaster caster(map);
  RandomStream random(3, "rays");
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d origin(-11.0 + 23.0 * random.uniform01(), -6.0 + 18.0 * random.uniform01());
    const double angle = 2.0 * M_PI * random.uniform01();
    const double range = 0.5 + 7.5 * random.uniform01();
    const RayHit grid = caster.cast(origin, angle, range);
    const RayHit every = caster.cast_every_segment(origin, angle, range);
    ASSERT_EQ(grid.hit, every.hit) << i;
    ASSERT_NEAR(grid.distance_m, every.distance_m, 1e-9) << i;
    ASSERT_NEAR(grid.incidence_rad, every.incidence_rad, 1e-9) << i;
    hits += grid.hit;
  }
  EXPECT_GT(hits, 5000);
  EXPECT_EQ(caster.segment_count(), 4 * (world.walls.size() + world.boxes.size()));
}

}  // namespace
}  // namespace driftlab
