// SPDX-License-Identifier: Apache-2.0
// Occupancy grids: merged blocks, map_server maps read and written, worlds
// made of grids, and the Bullet world extruded from a grid agreeing with the
// grid cell by cell along rays.
#include "estimators/occupancy_grid.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "estimators/free_space.h"
#include "estimators/map_ray_caster.h"
#include "sim/config/yaml_reader.h"
#include "sim/model/map_image.h"
#include "sim/model/map_server_map.h"
#include "sim/model/world_description.h"
#include "sim/model/world_map.h"
#include "sim/physics/physics_world.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;
using driftlab::testing::TempDir;
constexpr CellState F = CellState::kFree, O = CellState::kOccupied, U = CellState::kUnknown;

// Rows given top to bottom, as they are drawn: '#' occupied, '.' free, '?' unknown.
OccupancyGrid drawn(const std::vector<std::string>& rows_top_down, double resolution_m = 1.0, Pose2 origin = {}) {
  const int rows = static_cast<int>(rows_top_down.size()), columns = static_cast<int>(rows_top_down[0].size());
  std::vector<CellState> cells;
  for (int row = rows - 1; row >= 0; --row) {
    for (const char c : rows_top_down[static_cast<std::size_t>(row)]) cells.push_back(c == '#' ? O : c == '.' ? F : U);
  }
  return OccupancyGrid(columns, rows, resolution_m, origin, cells);
}

// Every cell of `state` in exactly one block, no other cell in any.
void expect_blocks_cover_exactly(const OccupancyGrid& grid, CellState state) {
  std::vector<int> covers(grid.cells().size(), 0);
  for (const GridBlock& b : grid.blocks(state)) {
    for (int y = b.row; y < b.row + b.rows; ++y) {
      for (int x = b.column; x < b.column + b.columns; ++x) ++covers[static_cast<std::size_t>(y * grid.columns() + x)];
    }
  }
  for (int y = 0; y < grid.rows(); ++y) {
    for (int x = 0; x < grid.columns(); ++x) {
      ASSERT_EQ(covers[static_cast<std::size_t>(y * grid.columns() + x)], grid.at(x, y) == state ? 1 : 0)
          << "cell " << x << ", " << y;
    }
  }
}

TEST(OccupancyGrid, BlocksCoverTheCellsOfAStateExactlyOnce) {
  const OccupancyGrid grid = drawn({"######",
                                    "#..?.#",
                                    "#.##.#",
                                    "#.##.#",
                                    "######"});
  expect_blocks_cover_exactly(grid, O);
  expect_blocks_cover_exactly(grid, F);
  expect_blocks_cover_exactly(grid, U);
  // The sweep: the bottom row whole, the two side columns, the 2x2 pillar, the top row.
  EXPECT_EQ(grid.blocks(O).size(), 5u);
  const GridBlock pillar = grid.blocks(O)[2];
  EXPECT_EQ(pillar.column, 2);
  EXPECT_EQ(pillar.row, 1);
  EXPECT_EQ(pillar.columns, 2);
  EXPECT_EQ(pillar.rows, 2);
  EXPECT_EQ(grid.blocks(U).size(), 1u);
  EXPECT_THROW(grid.blocks(O, 4), std::length_error);
}

TEST(OccupancyGrid, ARotatedOriginPlacesCellsAndBlocksInTheMapFrame) {
  // Origin at (2, 1), turned 90°: the grid's x axis is the map's y.
  const OccupancyGrid grid = drawn({"#.", "##"}, 0.5, {2.0, 1.0, M_PI / 2});
  const Eigen::Vector2d centre = grid.cell_center(1, 0);  // grid (0.75, 0.25)
  EXPECT_NEAR(centre.x(), 2.0 - 0.25, 1e-12);
  EXPECT_NEAR(centre.y(), 1.0 + 0.75, 1e-12);
  int column = -1, row = -1;
  ASSERT_TRUE(grid.cell_of(centre, &column, &row));
  EXPECT_EQ(column, 1);
  EXPECT_EQ(row, 0);
  EXPECT_FALSE(grid.cell_of({2.1, 1.1}, &column, &row));  // behind the grid's x axis
  const MapRectangle bottom = grid.rectangle(grid.blocks(O)[0]);  // the whole bottom row
  EXPECT_NEAR(bottom.center_m.x(), 2.0 - 0.25, 1e-12);
  EXPECT_NEAR(bottom.center_m.y(), 1.5, 1e-12);
  EXPECT_NEAR(bottom.half_extents_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(bottom.half_extents_m.y(), 0.25, 1e-12);
  EXPECT_NEAR(bottom.yaw_rad, M_PI / 2, 1e-12);
}

TEST(OccupancyGrid, TheOfficeRoundTripsThroughItsGridCellForCell) {
  const Map2D office = build_map(load_world(source_path("worlds/office.yaml")));
  const OccupancyGrid grid = OccupancyGrid::from_map(office, 0.05);
  EXPECT_EQ(grid.columns(), 424);
  EXPECT_EQ(grid.rows(), 324);
  EXPECT_DOUBLE_EQ(grid.origin().x_m, -10.1);
  EXPECT_DOUBLE_EQ(grid.origin().y_m, -5.1);
  // A cell is occupied exactly where its centre lies inside a wall or a box.
  for (int y = 0; y < grid.rows(); y += 3) {
    for (int x = 0; x < grid.columns(); x += 3) {
      bool inside = false;
      for (const MapRectangle& r : office.rectangles()) inside = inside || r.contains(grid.cell_center(x, y));
      ASSERT_EQ(grid.at(x, y) == O, inside) << x << ", " << y;
    }
  }
  const Map2D from_grid = grid.to_map();
  EXPECT_LT(from_grid.rectangles().size(), 120u) << "merged blocks, not one box a cell";
  const OccupancyGrid again = OccupancyGrid::from_map(from_grid, 0.05);
  ASSERT_EQ(again.columns(), grid.columns());
  ASSERT_EQ(again.rows(), grid.rows());
  EXPECT_DOUBLE_EQ(again.origin().x_m, grid.origin().x_m);
  EXPECT_DOUBLE_EQ(again.origin().y_m, grid.origin().y_m);
  EXPECT_TRUE(again.cells() == grid.cells());
}

TEST(OccupancyGrid, FreeSpaceHoldsNoPoseWhereTheMapDoesNotKnow) {
  // A 4 m room with an unknown 1 m square in its middle (a SLAM hole).
  std::vector<std::string> rows(40, std::string(40, '.'));
  for (int i = 0; i < 40; ++i) rows[0][i] = rows[39][i] = rows[i][0] = rows[i][39] = '#';
  for (int y = 15; y < 25; ++y) {
    for (int x = 15; x < 25; ++x) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = '?';
  }
  const OccupancyGrid grid = drawn(rows, 0.1);
  const Map2D map = grid.to_map();
  ASSERT_EQ(map.unknown().size(), 1u);
  const FreeSpace space(map, 0.05, 0.0);
  RandomStream random(3, "poses");
  for (int i = 0; i < 20000; ++i) {
    const Pose2 pose = space.sample_pose(random);
    ASSERT_FALSE(pose.x_m > 1.5 && pose.x_m < 2.5 && pose.y_m > 1.5 && pose.y_m < 2.5) << pose.x_m << ", " << pose.y_m;
  }
  // The same room known whole has the hole's square metre more.
  for (auto& row : rows) {
    for (char& c : row) c = c == '?' ? '.' : c;
  }
  const FreeSpace known(drawn(rows, 0.1).to_map(), 0.05, 0.0);
  EXPECT_NEAR(known.free_area_m2() - space.free_area_m2(), 1.0, 1e-9);
}

TEST(MapServerMap, PixelsBecomeCellsAsMapServerAndAmclReadThem) {
  MapServerSettings s;
  const auto cell = [&](std::uint8_t v) { return map_server_cell(s, &v, 1); };
  // p = (255 - v)/255: occupied above 0.65, free below 0.196.
  EXPECT_EQ(cell(0), O);
  EXPECT_EQ(cell(89), O);    // p = 0.6510
  EXPECT_EQ(cell(90), U);    // p = 0.6471
  EXPECT_EQ(cell(205), U);   // p = 0.1961: map_saver's unknown
  EXPECT_EQ(cell(206), F);   // p = 0.1922
  EXPECT_EQ(cell(254), F);
  s.negate = true;           // p = v/255
  EXPECT_EQ(cell(0), F);
  EXPECT_EQ(cell(255), O);
  s.negate = false;
  const std::uint8_t rgb_dark[3] = {0, 30, 60}, rgba_clear[4] = {255, 255, 255, 100};
  EXPECT_EQ(map_server_cell(s, rgb_dark, 3), O);   // the mean, 30
  EXPECT_EQ(map_server_cell(s, rgba_clear, 4), F); // trinary ignores alpha
  s.mode = MapServerMode::kScale;
  EXPECT_EQ(map_server_cell(s, rgba_clear, 4), U); // scale: not opaque is unknown
  s.mode = MapServerMode::kRaw;
  EXPECT_EQ(cell(0), F);
  EXPECT_EQ(cell(100), O);
  EXPECT_EQ(cell(50), U);
  EXPECT_EQ(cell(255), U);
}

// A 3 x 2 map: the image's top row is the grid's last.
const char kSmallPgm[] = "P2\n# a comment\n3 2\n255\n0 254 205\n254 254 0\n";

TEST(MapServerMap, TheImagesTopRowIsTheGridsLastAndTheOriginItsLowerLeftCorner) {
  const PixelImage image = decode_map_image(kSmallPgm, "small.pgm");
  MapServerSettings s;
  s.resolution_m = 0.5;
  s.origin = {-1.0, 2.0, 0.0};
  const OccupancyGrid grid = map_server_grid(s, image);
  EXPECT_EQ(grid.at(0, 1), O);
  EXPECT_EQ(grid.at(1, 1), F);
  EXPECT_EQ(grid.at(2, 1), U);
  EXPECT_EQ(grid.at(2, 0), O);
  EXPECT_EQ(grid.at(0, 0), F);
  EXPECT_NEAR(grid.cell_center(2, 0).x(), -1.0 + 1.25, 1e-12);
  EXPECT_NEAR(grid.cell_center(2, 0).y(), 2.0 + 0.25, 1e-12);
}

TEST(MapServerMap, PgmPlainBinarySixteenBitAndPngDecodeToTheSamePixels) {
  const PixelImage plain = decode_map_image(kSmallPgm, "a.pgm");
  const PixelImage binary = decode_map_image(encode_pgm(plain), "b.pgm");
  EXPECT_EQ(binary.pixels, plain.pixels);
  // 16 bits a sample, big-endian, maxval 65535: 0, 65278 (254·257), 52685 (205·257), ...
  std::string wide = "P5 3 2 65535\n";
  for (const std::uint8_t v : plain.pixels) wide += {static_cast<char>(v), static_cast<char>(v)};
  EXPECT_EQ(decode_map_image(wide, "c.pgm").pixels, plain.pixels);
  const PixelImage png = decode_map_image(encode_png(3, 2, 1, plain.pixels.data()), "d.png");
  EXPECT_EQ(png.channels, 1);
  EXPECT_EQ(png.pixels, plain.pixels);
}

TEST(MapServerMap, AWorldsGridWrittenAndReadBackGivesItsCells) {
  TempDir dir;
  const OccupancyGrid grid = OccupancyGrid::from_map(build_map(load_world(source_path("worlds/office.yaml"))), 0.05);
  for (const bool png : {true, false}) {
    const std::string image = png ? "office.png" : "office.pgm";
    const MapServerFiles files = encode_map_server_map(grid, image, png);
    dir.write(image, files.image);
    const std::string yaml = dir.write(png ? "office_png.yaml" : "office_pgm.yaml", files.yaml);
    const OccupancyGrid back = load_map_server_map(yaml);
    EXPECT_EQ(back.columns(), grid.columns());
    EXPECT_DOUBLE_EQ(back.origin().x_m, grid.origin().x_m);
    EXPECT_DOUBLE_EQ(back.resolution_m(), grid.resolution_m());
    EXPECT_TRUE(back.cells() == grid.cells()) << image;
  }
}

TEST(MapServerMap, TheShippedOfficeMapIsTheOfficeWorldsGrid) {
  const OccupancyGrid shipped = load_map_server_map(source_path("worlds/office_map.yaml"));
  const OccupancyGrid made = OccupancyGrid::from_map(build_map(load_world(source_path("worlds/office.yaml"))), 0.05);
  EXPECT_TRUE(shipped.cells() == made.cells()) << "regenerate it: driftlab map worlds/office.yaml --out worlds/office_map.yaml";
  const WorldDescription world = load_world(source_path("worlds/office_map.yaml"));
  EXPECT_EQ(world.walls.size(), 0u);
  EXPECT_EQ(world.boxes.size(), shipped.blocks(O).size());
  EXPECT_EQ(world.unknown_regions.size(), shipped.blocks(U).size());
  EXPECT_DOUBLE_EQ(world.boxes[0].size_m[2], 0.5);
}

TEST(MapCommand, WritesTheShippedMapAndNeverReplacesAFileItDidNotWrite) {
  TempDir dir;
  const std::string out = dir.path("office.yaml");
  const auto written = driftlab::testing::run_driftlab("map " + source_path("worlds/office.yaml") + " --out " + out);
  ASSERT_EQ(written.exit_code, 0) << written.out;
  EXPECT_EQ(written.out, out + ": office at 0.05 m, 424 x 324 cells (6533 occupied, 78262 free, 52581 unknown); image office.png\n");
  EXPECT_EQ(driftlab::testing::read_file(dir.path("office.png")), driftlab::testing::read_file(source_path("worlds/office_map.png")));
  // Its own files it replaces; a file of the user's it leaves as it is.
  EXPECT_EQ(driftlab::testing::run_driftlab("map " + source_path("worlds/office.yaml") + " --out " + out).exit_code, 0);
  dir.write("mine.pgm", "my notes\n");
  const auto refused = driftlab::testing::run_driftlab("map " + source_path("worlds/office.yaml") + " --out " +
                                                       dir.path("mine.yaml") + " --format pgm");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find("mine.pgm: exists and is not a file driftlab wrote; refusing to replace it"), std::string::npos)
      << refused.out;
  EXPECT_EQ(driftlab::testing::read_file(dir.path("mine.pgm")), "my notes\n");
  EXPECT_FALSE(std::filesystem::exists(dir.path("mine.yaml")));
}

// The first occupied cell along a ray, walked cell by cell (Amanatides and
// Woo): the distance at which the ray enters it, or -1 within `range_m`.
double grid_walk(const OccupancyGrid& grid, Eigen::Vector2d from, double angle, double range_m) {
  const double r = grid.resolution_m();
  const Eigen::Vector2d p = (from - Eigen::Vector2d(grid.origin().x_m, grid.origin().y_m)) / r;  // yaw 0
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const double dt_x = std::abs(1.0 / d.x()), dt_y = std::abs(1.0 / d.y());
  double t_x = (d.x() > 0 ? x + 1 - p.x() : p.x() - x) * dt_x, t_y = (d.y() > 0 ? y + 1 - p.y() : p.y() - y) * dt_y;
  double t = 0.0;
  while (t * r <= range_m) {
    if (x < 0 || y < 0 || x >= grid.columns() || y >= grid.rows()) return -1.0;
    if (grid.at(x, y) == O) return t * r;
    if (t_x < t_y) {
      t = t_x, t_x += dt_x, x += step_x;
    } else {
      t = t_y, t_y += dt_y, y += step_y;
    }
  }
  return -1.0;
}

TEST(OccupancyGridWorld, BulletAndTheMapAgreeWithTheGridCellByCellAlongRays) {
  const std::string file = source_path("worlds/office_map.yaml");
  const OccupancyGrid grid = load_map_server_map(file);
  PhysicsWorld physics(load_world(file), PhysicsSettings{});
  const MapRayCaster caster(build_map(physics.world()));
  const FreeSpace space(build_map(physics.world()), 0.05, 0.0);
  RandomStream random(7, "rays");
  const double range_m = 8.0, height_m = 0.2;
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2 from = space.sample_pose(random);
    const double expected = grid_walk(grid, {from.x_m, from.y_m}, from.theta_rad, range_m);
    const btVector3 a(from.x_m, from.y_m, height_m);
    const btVector3 b = a + range_m * btVector3(std::cos(from.theta_rad), std::sin(from.theta_rad), 0.0);
    btCollisionWorld::ClosestRayResultCallback result(a, b);
    result.m_collisionFilterGroup = kChassisGroup;
    result.m_collisionFilterMask = kObstacleGroup;
    physics.dynamics().rayTest(a, b, result);
    const RayHit map = caster.cast({from.x_m, from.y_m}, from.theta_rad, range_m);
    ASSERT_EQ(result.hasHit(), expected >= 0.0) << "ray " << i;
    ASSERT_EQ(map.hit, expected >= 0.0) << "ray " << i;
    if (expected < 0.0) continue;
    ++hits;
    EXPECT_NEAR(result.m_closestHitFraction * range_m, expected, 1e-6) << "ray " << i;
    EXPECT_NEAR(map.distance_m, expected, 1e-9) << "ray " << i;
  }
  EXPECT_GT(hits, 2500);
}

}  // namespace
}  // namespace driftlab
