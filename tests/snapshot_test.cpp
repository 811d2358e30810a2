// SPDX-License-Identifier: Apache-2.0
// Pixels of a tiny known scene: walls where the map says, the robot where
// its pose projects, a covariance ellipse of the right extent.
#include "sim/render/snapshot_renderer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimators/gaussian_pose.h"
#include "sim/model/png_codec.h"
#include "sim/session/snapshot_settings.h"

namespace driftlab {
namespace {

WorldDescription tiny_world() {
  WorldDescription world;
  world.name = "tiny";
  world.surfaces = {{"tile", 0.9}};
  world.walls.push_back({{0.0, 0.0}, {10.0, 0.0}, 0.2, 0.5});
  world.walls.push_back({{0.0, 5.0}, {10.0, 5.0}, 0.2, 0.5});
  return world;
}

bool same_colour(Rgba a, Rgba b, int tolerance = 12) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

class SnapshotTest : public ::testing::Test {
 protected:
  WorldDescription world_ = tiny_world();
  SnapshotRenderer renderer_{400, 240};
};

TEST_F(SnapshotTest, HasTheRequestedSizeAndDrawsWallsAndRobotWhereTheyProject) {
  SnapshotScene scene;
  scene.world = &world_;
  scene.robot_footprint_base = {{0.2, 0.2}, {-0.2, 0.2}, {-0.2, -0.2}, {0.2, -0.2}};
  scene.truth = {5.0, 2.5, 0.0};
  const RgbaImage image = renderer_.render(scene, {});
  ASSERT_EQ(image.width, 400);
  ASSERT_EQ(image.height, 240);
  // The middle of the lower wall.
  const Eigen::Vector2d wall = renderer_.to_pixel({5.0, 0.0});
  EXPECT_TRUE(same_colour(image.at(static_cast<int>(wall.x()), static_cast<int>(wall.y())), kWallColour));
  // The robot's centre: on its heading line (truth colour), 2 px ahead of the centre.
  const Eigen::Vector2d centre = renderer_.to_pixel({5.0, 2.5});
  EXPECT_NEAR(centre.x(), 200.0, 1.0);  // the tiny world is centred
  const Rgba on_heading = image.at(static_cast<int>(std::lround(centre.x())) + 2, static_cast<int>(std::lround(centre.y())));
  EXPECT_TRUE(same_colour(on_heading, kTruthColour, 60)) << int(on_heading.r) << "," << int(on_heading.g);
  // Far from everything: the floor.
  EXPECT_FALSE(same_colour(image.at(20, 200), kWallColour));
  // And it encodes as a PNG.
  const std::string png = encode_png(image.width, image.height, 4, image.pixels.data());
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(SnapshotTest, AnEllipseSpansItsCovarianceWithinAPixel) {
  SnapshotScene scene;
  scene.world = &world_;
  scene.truth = {1.0, 1.0, 0.0};
  SnapshotEstimate estimate;
  estimate.name = "gaussian";
  estimate.pose = {6.0, 2.5, M_PI / 2.0};  // the arrow points up, off the ellipse's horizontal axis
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C(0, 0) = 0.25;  // σx = 0.5 m
  C(1, 1) = 0.04;
  C(2, 2) = 0.01;
  estimate.covariance = C;
  scene.estimates.push_back(estimate);
  const RgbaImage image = renderer_.render(scene, {});
  const double semi_major_px = error_ellipse(C.topLeftCorner<2, 2>(), 0.95).semi_major_m * renderer_.pixels_per_metre();
  const Eigen::Vector2d centre = renderer_.to_pixel({6.0, 2.5});
  const int row = static_cast<int>(std::lround(centre.y()));
  // The outermost pixels of the ellipse's colour on its horizontal axis.
  int left = image.width, right = -1;
  for (int x = 0; x < image.width; ++x) {
    if (same_colour(image.at(x, row), estimate_colour(0), 70)) {
      left = std::min(left, x);
      right = std::max(right, x);
    }
  }
  ASSERT_LT(left, right);
  // Measured between pixel centres (pixel x covers [x, x + 1)).
  EXPECT_NEAR(right + 0.5 - centre.x(), semi_major_px, 1.0);
  EXPECT_NEAR(centre.x() - (left + 0.5), semi_major_px, 1.0);
}

std::vector<std::string> legend_words(const SnapshotScene& scene) {
  std::vector<std::string> words;
  for (const SnapshotLegendRow& row : snapshot_legend(scene)) words.push_back(row.words);
  return words;
}

// Every request's times, in time order: kEvery from one interval on up to
// the end, kAt past the end at the end's time, kEnd flagged as the end.
TEST(SnapshotTimes, EveryRequestsTimesInTimeOrderWithTheEndFlagged) {
  const std::vector<SnapshotRequest> requests = {{SnapshotRequest::Kind::kEnd, 0.0},
                                                 {SnapshotRequest::Kind::kEvery, 2.5},
                                                 {SnapshotRequest::Kind::kAt, 7.0},
                                                 {SnapshotRequest::Kind::kAt, 100.0}};
  const std::vector<SnapshotTime> times = snapshot_times(requests, 10.0);
  const std::vector<double> expected_t = {2.5, 5.0, 7.0, 7.5, 10.0, 10.0, 10.0};
  ASSERT_EQ(times.size(), expected_t.size());
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(times[i].t_s, expected_t[i]) << i;
  // Among the three at 10 s, in request order: the end first, then every's and at's.
  EXPECT_TRUE(times[4].end);
  EXPECT_FALSE(times[5].end);
  EXPECT_FALSE(times[6].end);
  EXPECT_TRUE(snapshot_times({}, 10.0).empty());
}

TEST(SnapshotLegend, ExplainsEveryKindOfMarkThePictureHolds) {
  WorldDescription world = tiny_world();
  SnapshotScene scene;
  scene.world = &world;
  SnapshotEstimate dead_reckoning;
  dead_reckoning.name = "dr";
  scene.estimates.push_back(dead_reckoning);
  EXPECT_EQ(legend_words(scene),
            (std::vector<std::string>{"truth: trail; robot outline and heading", "dr: arrow, trail", "floor: tile, friction 0.90"}));

  // A filter with a covariance and samples, sonar readings, a carpet, a door.
  world.surfaces.push_back({"carpet", 0.75});
  world.floor_regions.push_back({1, {1.0, 1.0}, {2.0, 2.0}});
  Artifact door;
  door.name = "door_1";
  door.kind = ArtifactKind::kDoor;
  door.width_m = 0.9;
  world.artifacts.push_back(door);
  SnapshotEstimate mcl;
  mcl.name = "mcl";
  mcl.covariance = Eigen::Matrix3d::Identity();
  mcl.samples = {{0.0, 0.0, 0.0}};
  scene.estimates.push_back(mcl);
  scene.sonar.push_back({});
  const std::vector<SnapshotLegendRow> rows = snapshot_legend(scene);
  EXPECT_EQ(legend_words(scene),
            (std::vector<std::string>{"truth: trail; robot outline and heading", "dr: arrow, trail",
                                      "mcl: arrow, trail, 95% ellipse", "mcl: 1 sample, darker = heavier",
                                      "sonar: direct echo", "sonar: multi-reflection", "sonar: false positive or random",
                                      "sonar: no echo (max range)", "floor: tile, friction 0.90",
                                      "floor: carpet, friction 0.75", "door"}));
  // The two estimates are told apart by their line pattern, not colour alone.
  EXPECT_NE(rows[1].stipple, rows[2].stipple);
}

}  // namespace
}  // namespace driftlab
