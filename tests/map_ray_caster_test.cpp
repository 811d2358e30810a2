// SPDX-License-Identifier: Apache-2.0
#include "estimators/map_ray_caster.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimators/random_stream.h"
#include "sim/model/map_server_map.h"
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

// first_hits_around() against first_hit() ray by ray: the same hit, t and
// segment, to the bit, from origins on a grid over the map's bounds.
void expect_circle_matches_each_ray(const Map2D& map, double origin_step_m, int rays, double range_m) {
  const MapRayCaster caster(map);
  const std::vector<Eigen::Vector2d> circle = MapRayCaster::circle_directions(rays);
  ASSERT_EQ(circle.size(), static_cast<std::size_t>(rays));
  Eigen::Vector2d lo, hi;
  ASSERT_TRUE(map.bounds(&lo, &hi));
  std::vector<MapRayCaster::CircleHit> hits;
  std::vector<std::uint32_t> near;
  long compared = 0, hit_count = 0;
  for (double y = lo.y() - 0.5; y <= hi.y() + 0.5; y += origin_step_m) {
    for (double x = lo.x() - 0.5; x <= hi.x() + 0.5; x += origin_step_m) {
      // The segments within range of a box round the origin, as a cone table's tile passes them.
      caster.segments_within({x - 0.3, y - 0.2}, {x + 0.1, y + 0.4}, range_m, &near);
      caster.first_hits_around({x, y}, circle, range_m, &near, &hits);
      ASSERT_EQ(hits.size(), circle.size());
      for (int k = 0; k < rays; ++k) {
        double t = 0.0;
        std::uint32_t segment = 0;
        const bool hit = caster.first_hit({x, y}, circle[static_cast<std::size_t>(k)], range_m, &t, &segment);
        const MapRayCaster::CircleHit& around = hits[static_cast<std::size_t>(k)];
        ASSERT_EQ(around.hit, hit) << "origin (" << x << ", " << y << ") ray " << k;
        if (!hit) continue;
        ASSERT_EQ(around.t, t) << "origin (" << x << ", " << y << ") ray " << k;
        ASSERT_EQ(around.segment, segment) << "origin (" << x << ", " << y << ") ray " << k;
        ++hit_count;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(hit_count, compared * rays / 5);  // many rays meet a wall: the comparison is not of misses
}

// The same from the ends of every segment of `map` and points a rounding,
// a micrometre and 2.5 cm from them: rays along walls and into corners.
void expect_circle_matches_each_ray_at_corners(const Map2D& map, int rays, double range_m) {
  const MapRayCaster caster(map);
  const std::vector<Eigen::Vector2d> circle = MapRayCaster::circle_directions(rays);
  std::vector<MapRayCaster::CircleHit> hits;
  long hit_count = 0, compared = 0;
  for (const Segment2& s : caster.segments()) {
    for (const Eigen::Vector2d& end : {s.from_m, s.to_m}) {
      for (const double offset : {0.0, 1e-15, 1e-6, 0.025}) {
        for (const Eigen::Vector2d& way : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1), Eigen::Vector2d(-1, 1)}) {
          const Eigen::Vector2d origin = end + offset * way;
          caster.first_hits_around(origin, circle, range_m, nullptr, &hits);  // every segment a candidate
          for (int k = 0; k < rays; ++k) {
            double t = 0.0;
            std::uint32_t segment = 0;
            const bool hit = caster.first_hit(origin, circle[static_cast<std::size_t>(k)], range_m, &t, &segment);
            const MapRayCaster::CircleHit& around = hits[static_cast<std::size_t>(k)];
            ASSERT_EQ(around.hit, hit) << "origin (" << origin.x() << ", " << origin.y() << ") ray " << k;
            if (!hit) continue;
            ASSERT_EQ(around.t, t) << "origin (" << origin.x() << ", " << origin.y() << ") ray " << k;
            ASSERT_EQ(around.segment, segment) << "origin (" << origin.x() << ", " << origin.y() << ") ray " << k;
            ++hit_count;
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(hit_count, compared * rays / 5);
}

TEST(MapRayCaster, ACircleOfRaysAtOnceGivesEachRaysFirstHitBitForBit) {
  for (const char* world : {"worlds/office.yaml", "worlds/room.yaml", "worlds/corridor.yaml", "worlds/hall.yaml",
                            "worlds/lab_floor.yaml"}) {
    SCOPED_TRACE(world);
    const Map2D map = build_map(load_world(driftlab::testing::source_path(world)));
    expect_circle_matches_each_ray(map, 0.13, 72, 5.0);  // the sonar cone table's circle
  }
  {
    SCOPED_TRACE("a room of 300 random pillars");
    Map2D pillars = driftlab::testing::square_room();
    RandomStream random(6, "pillars");
    for (int i = 0; i < 300; ++i) {
      pillars.add_rectangle({{3.6 * (random.uniform01() - 0.5), 3.6 * (random.uniform01() - 0.5)},
                             {0.02 + 0.05 * random.uniform01(), 0.02 + 0.05 * random.uniform01()},
                             M_PI * random.uniform01()});
    }
    expect_circle_matches_each_ray(pillars, 0.07, 72, 5.0);
  }
  SCOPED_TRACE("the office as a map_server map");
  const Map2D grid_map = load_map_server_map(driftlab::testing::source_path("worlds/office_map.yaml")).to_map();
  expect_circle_matches_each_ray(grid_map, 0.29, 72, 5.0);
  // Other circles and ranges; origins on the room's diagonals and axes send
  // rays straight into its corners, where two walls' hits tie.
  const Map2D room = driftlab::testing::square_room();
  expect_circle_matches_each_ray(room, 0.05, 8, 10.0);
  expect_circle_matches_each_ray(room, 0.1, 360, 3.0);
  expect_circle_matches_each_ray(room, 0.25, 4, 1.0);
  SCOPED_TRACE("from the walls' corners");
  expect_circle_matches_each_ray_at_corners(room, 72, 5.0);
  expect_circle_matches_each_ray_at_corners(room, 8, 5.0);
  expect_circle_matches_each_ray_at_corners(build_map(load_world(driftlab::testing::source_path("worlds/office.yaml"))),
                                            72, 5.0);
  expect_circle_matches_each_ray_at_corners(grid_map, 72, 5.0);
}

}  // namespace
}  // namespace driftlab
