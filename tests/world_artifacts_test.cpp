// SPDX-License-Identifier: Apache-2.0
// Artifacts make walls with the right openings, and the Bullet world and the
// estimators' map are the same walls.
#include "sim/model/world_artifacts.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/physics/physics_world.h"
#include "sim/model/world_map.h"
#include "test_support.h"

namespace driftlab {
namespace {

double total_length(const std::vector<Wall>& walls) {
  double sum = 0.0;
  for (const Wall& w : walls) sum += std::hypot(w.to_m[0] - w.from_m[0], w.to_m[1] - w.from_m[1]);
  return sum;
}

TEST(WorldArtifacts, ACorridorIsTwoSideWalls) {
  const auto walls = walls_with_artifacts({}, {{"c", ArtifactKind::kCorridor, {0, 0, 0}, 2.0, 10.0}}, {});
  ASSERT_EQ(walls.size(), 2u);
  EXPECT_DOUBLE_EQ(walls[0].from_m[1], -1.0);
  EXPECT_DOUBLE_EQ(walls[1].from_m[1], 1.0);
  EXPECT_NEAR(total_length(walls), 20.0, 1e-12);
}

TEST(WorldArtifacts, ADoorCutsAnOpeningOfItsWidth) {
  const auto walls = walls_with_artifacts({}, {{"c", ArtifactKind::kCorridor, {0, 0, 0}, 2.0, 10.0},
                                               {"d", ArtifactKind::kDoor, {1.0, 1.0, 0.0}, 0.9, 0.0}},
                                          {});
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_NEAR(total_length(walls), 20.0 - 0.9, 1e-12);
  EXPECT_NEAR(walls[1].to_m[0], 0.55, 1e-12);
  EXPECT_NEAR(walls[2].from_m[0], 1.45, 1e-12);
}

TEST(WorldArtifacts, AWallAcrossACorridorsEndStaysWholeWhenTheYawIsRounded) {
  // office.yaml's north corridor: yaw 1.5707963 (π/2 to 7 digits) and a
  // plain wall closing its end. The rounding tilts the corridor by 3e-8 rad;
  // the end wall once lost half its length to it, leaving the corridor open.
  const Wall end{{5.0, 11.0}, {7.0, 11.0}, 0.1, 0.6};
  const auto walls =
      walls_with_artifacts({end}, {{"c", ArtifactKind::kCorridor, {6.0, 5.5, 1.5707963}, 2.0, 11.0}}, {});
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_NEAR(total_length(walls), 2.0 + 2.0 * 11.0, 1e-6);
}

TEST(WorldArtifacts, ATJunctionOpensOneCorridorIntoTheOther) {
  // Main corridor along x; a branch north from a junction at x = 6.
  const auto walls = walls_with_artifacts(
      {}, {{"main", ArtifactKind::kCorridor, {0, 0, 0}, 2.0, 20.0},
           {"branch", ArtifactKind::kCorridor, {6.0, 5.5, M_PI / 2.0}, 2.0, 11.0},
           {"j", ArtifactKind::kJunction, {6.0, 0.0, 0.0}, 2.0, 0.0}},
      {});
  // Main: south wall 20 m (its junction stretch replaced by the junction's
  // side), north wall 18 m; branch: 2 × 10 m above the junction.
  EXPECT_NEAR(total_length(walls), 20.0 + 18.0 + 20.0, 1e-9);
  for (const Wall& w : walls) {
    // Nothing is left across the branch's mouth (y = 1, 5 < x < 7).
    const bool across_mouth = std::abs(w.from_m[1] - 1.0) < 1e-9 && std::abs(w.to_m[1] - 1.0) < 1e-9 &&
                              std::max(w.from_m[0], w.to_m[0]) > 5.0 + 1e-9 && std::min(w.from_m[0], w.to_m[0]) < 7.0 - 1e-9;
    EXPECT_FALSE(across_mouth) << w.from_m[0] << "," << w.from_m[1] << " -> " << w.to_m[0] << "," << w.to_m[1];
  }
}

TEST(WorldArtifacts, CrossingCorridorsCutEachOthersWalls) {
  const auto walls = walls_with_artifacts({}, {{"a", ArtifactKind::kCorridor, {0, 0, 0}, 2.0, 10.0},
                                               {"b", ArtifactKind::kCorridor, {0, 0, M_PI / 2.0}, 2.0, 10.0}},
                                          {});
  EXPECT_EQ(walls.size(), 8u);
  EXPECT_NEAR(total_length(walls), 4.0 * 8.0, 1e-9);
}

TEST(OfficeWorld, BulletAndTheMapHaveTheSameWallsSegmentBySegment) {
  const WorldDescription world = load_world(driftlab::testing::source_path("worlds/office.yaml"));
  const Map2D map = build_map(world);
  const PhysicsWorld physics(world, PhysicsSettings{});
  const std::vector<MapRectangle> bullet = physics.obstacle_footprints();
  ASSERT_EQ(bullet.size(), map.rectangles().size());
  ASSERT_EQ(bullet.size(), world.walls.size() + world.boxes.size());
  for (std::size_t i = 0; i < bullet.size(); ++i) {
    const auto from_bullet = bullet[i].corners();
    const auto from_map = map.rectangles()[i].corners();
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT((from_bullet[k] - from_map[k]).norm(), 1e-9) << "obstacle " << i << " corner " << k;
    }
  }
  EXPECT_EQ(map.segments().size(), 4 * bullet.size());
  ASSERT_NE(world.find_artifact("door_3"), nullptr);
  EXPECT_EQ(world.find_artifact("door_3")->kind, ArtifactKind::kDoor);
}

TEST(LabFloorWorld, LoadsWithEveryCornerClosed) {
  const WorldDescription world = load_world(driftlab::testing::source_path("worlds/lab_floor.yaml"));
  EXPECT_EQ(world.artifacts.size(), 15u);
  // Ring: inner and outer corridor walls, the junctions' outer corners, doors cut.
  double length = total_length(world.walls);
  EXPECT_NEAR(length, 166.0 - 4 * 0.9 - 2 * 1.2, 1e-6);
}

}  // namespace
}  // namespace driftlab
