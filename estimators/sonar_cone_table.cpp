// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_cone_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace driftlab {

namespace {

// What a table is built from: the walls, the free space's grid and the cells
// it covers, and the settings. Two equal keys build the same table.
struct TableKey {
  std::vector<Segment2> segments;
  int columns = 0, rows = 0;
  double cell_m = 0.0, origin_x_m = 0.0, origin_y_m = 0.0;
  std::vector<bool> covered;
  SonarConeTableSettings settings;

  bool operator==(const TableKey& o) const {
    const auto same_segment = [](const Segment2& a, const Segment2& b) { return a.from_m == b.from_m && a.to_m == b.to_m; };
    const SonarConeTableSettings& s = settings;
    const SonarConeTableSettings& t = o.settings;
    return columns == o.columns && rows == o.rows && cell_m == o.cell_m && origin_x_m == o.origin_x_m &&
           origin_y_m == o.origin_y_m && s.range_m == t.range_m && s.cone_half_angle_rad == t.cone_half_angle_rad &&
           s.rays_per_cone == t.rays_per_cone && s.reflection_limit_rad == t.reflection_limit_rad &&
           s.heading_step_rad == t.heading_step_rad && s.ray_by_ray == t.ray_by_ray && covered == o.covered &&
           std::equal(segments.begin(), segments.end(), o.segments.begin(), o.segments.end(), same_segment);
  }
};

std::mutex shared_mutex;
std::optional<TableKey> shared_key;
std::shared_ptr<const SonarConeTable> shared_table;

}  // namespace

std::vector<bool> SonarConeTable::covered_cells(const FreeSpace& space) {
  // The enclosed cells and, for a sonar right up against a wall, their
  // neighbours that are not inside an obstacle.
  const int columns = space.columns(), grid_rows = space.rows();
  const std::size_t cells = static_cast<std::size_t>(columns) * static_cast<std::size_t>(grid_rows);
  std::vector<bool> covered(cells, false);
  for (std::size_t c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::int64_t>(c);
    bool is_covered = space.enclosed(cell);
    if (!is_covered && !space.solid(cell)) {
      const int x = static_cast<int>(cell % columns), y = static_cast<int>(cell / columns);
      for (int dy = -1; dy <= 1 && !is_covered; ++dy) {
        for (int dx = -1; dx <= 1 && !is_covered; ++dx) {
          const int nx = x + dx, ny = y + dy;
          is_covered = nx >= 0 && ny >= 0 && nx < columns && ny < grid_rows &&
                       space.enclosed(static_cast<std::int64_t>(ny) * columns + nx);
        }
      }
    }
    covered[c] = is_covered;
  }
  return covered;
}

std::shared_ptr<const SonarConeTable> SonarConeTable::shared(const Map2D& map, const FreeSpace& space,
                                                             const SonarConeTableSettings& settings) {
  TableKey key{map.segments(), space.columns(), space.rows(), space.cell_m(), space.origin_m().x(),
               space.origin_m().y(), covered_cells(space), settings};
  {
    std::lock_guard<std::mutex> lock(shared_mutex);
    if (shared_key && *shared_key == key) return shared_table;
    // A table for other walls or settings: let the last one go before
    // building, so a process holds at most one beyond its filters'.
    shared_key.reset();
    shared_table.reset();
  }
  auto table = std::shared_ptr<const SonarConeTable>(new SonarConeTable(map, space, settings, key.covered));
  std::lock_guard<std::mutex> lock(shared_mutex);
  shared_key = std::move(key);
  shared_table = table;
  return table;
}

void SonarConeTable::forget_shared() {
  std::lock_guard<std::mutex> lock(shared_mutex);
  shared_key.reset();
  shared_table.reset();
}

SonarConeTable::SonarConeTable(const Map2D& map, const FreeSpace& space, const SonarConeTableSettings& settings)
    : SonarConeTable(map, space, settings, covered_cells(space)) {}

// Long: one build in stages that share the grid's geometry, the heading·segment
// pairs and the threads' tiles; each stage is named by the comment before it.
SonarConeTable::SonarConeTable(const Map2D& map, const FreeSpace& space, const SonarConeTableSettings& settings,
                               const std::vector<bool>& covered)
    : settings_(settings),
      caster_(map),
      offsets_(cone_ray_offsets(settings.cone_half_angle_rad, settings.rays_per_cone)) {
  if (!(settings.heading_step_rad > 0.0) || !(settings.range_m > 0.0)) {
    throw std::invalid_argument("sonar cone table: heading step and range must be > 0");
  }
  if (offsets_.size() >= kNotPlane) throw std::invalid_argument("sonar cone table: at most 127 rays per cone");
  for (double offset : offsets_) {
    ray_cos_sin_.push_back(std::cos(offset));
    ray_cos_sin_.push_back(std::sin(offset));
  }
  for (int i = 0; i < 256; ++i) {
    normal_cos_sin_[static_cast<std::size_t>(2 * i)] = std::cos(i * (2.0 * M_PI / 256.0));
    normal_cos_sin_[static_cast<std::size_t>(2 * i + 1)] = std::sin(i * (2.0 * M_PI / 256.0));
  }
  headings_ = static_cast<int>(std::lround(2.0 * M_PI / settings.heading_step_rad));
  if (headings_ < 4) headings_ = 4;
  heading_step_rad_ = 2.0 * M_PI / headings_;
  inverse_heading_step_ = 1.0 / heading_step_rad_;
  distance_unit_m_ = settings_.range_m / 65534.0;
  columns_ = space.columns();
  rows_ = space.rows();
  cell_m_ = space.cell_m();
  inverse_cell_m_ = 1.0 / cell_m_;
  grid_origin_x_m_ = space.origin_m().x();
  grid_origin_y_m_ = space.origin_m().y();

  // One ray per heading from each cell centre, then each cone from its rays.
  const std::size_t cells = covered.size();
  row_of_cell_.assign(cells, -1);
  std::int32_t rows = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    if (covered[c]) row_of_cell_[c] = rows++;
  }
  row_count_ = static_cast<std::uint32_t>(rows);
  const int columns = space.columns(), grid_rows = space.rows();
  entries_.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(headings_));
  // cone_echo()'s choice, made on first_hit()'s bare answers, and what an
  // entry keeps of the chosen ray's hit besides its distance: both depend on
  // the ray's heading and the segment alone. For a map of up to kMostPairs
  // heading·segment pairs (16 bytes each while the table builds) they are
  // worked out once a pair, for a larger map once a ray.
  struct HitShape {
    bool direct = false;         // |cos φ| = |direction × edge| reaches cos(limit): a direct return
    bool plane = false;          // φ within kPlaneLimit_rad: the entry holds the plane
    std::uint8_t angle = 0;      // the entry's angle: the plane's normal, or φ
    double cos_incidence = 1.0;  // a plane's D = d · cos φ
  };
  const std::vector<Eigen::Vector2d> directions = MapRayCaster::circle_directions(headings_);
  std::vector<Eigen::Vector2d> edges;
  for (const Segment2& segment : caster_.segments()) edges.push_back((segment.to_m - segment.from_m).normalized());
  const double cos_limit = std::cos(settings_.reflection_limit_rad);
  const auto shape_of = [&](std::size_t h, std::uint32_t segment) {
    const Eigen::Vector2d& u = directions[h];
    const Eigen::Vector2d& e = edges[segment];
    const RayHit hit = caster_.make_hit(u, 0.0, segment);
    HitShape shape;
    shape.direct = std::abs(u.x() * e.y() - u.y() * e.x()) >= cos_limit;
    shape.plane = hit.incidence_rad <= kPlaneLimit_rad;
    if (shape.plane) {
      long normal = std::lround(hit.normal_rad / (2.0 * M_PI) * 256.0) % 256;
      if (normal < 0) normal += 256;
      shape.angle = static_cast<std::uint8_t>(normal);
      shape.cos_incidence = std::cos(hit.incidence_rad);
    } else {
      shape.angle = static_cast<std::uint8_t>(std::lround(std::min(1.0, hit.incidence_rad / (0.5 * M_PI)) * 255.0));
    }
    return shape;
  };
  constexpr std::size_t kMostPairs = std::size_t{1} << 20;
  const std::size_t segment_count = caster_.segment_count();
  const bool by_pair = static_cast<std::size_t>(headings_) * segment_count <= kMostPairs;
  std::vector<HitShape> pair_shapes(by_pair ? static_cast<std::size_t>(headings_) * segment_count : 0);
  for (std::size_t pair = 0; pair < pair_shapes.size(); ++pair) {
    pair_shapes[pair] = shape_of(pair / segment_count, static_cast<std::uint32_t>(pair % segment_count));
  }
  // The cone's rays as offsets into the circle, in [0, headings).
  std::vector<int> ray_steps;
  for (const double offset : offsets_) {
    const int steps = static_cast<int>(std::lround(offset / heading_step_rad_)) % headings_;
    ray_steps.push_back(steps < 0 ? steps + headings_ : steps);
  }
  // Each cell's rays are cast at once by first_hits_around(), a tile of
  // kTile × kTile cells at a time among the segments within range of the
  // tile (so a cell's cost grows with the walls near it, not with the map's).
  // Where more than kMostNear segments lie within range (clutter: a pillar
  // every metre), most are hidden behind nearer ones, which the grid walk
  // never visits: such a tile's rays, and the reference build's, are cast
  // one at a time. Both ways give the same table, so the choice is speed's.
  constexpr int kTile = 16;
  constexpr std::size_t kMostNear = 640;
  const int columns_in_tiles = (columns + kTile - 1) / kTile, rows_in_tiles = (grid_rows + kTile - 1) / kTile;
  const std::size_t tiles = static_cast<std::size_t>(columns_in_tiles) * static_cast<std::size_t>(rows_in_tiles);
  auto fill_tile = [&](std::size_t tile, std::vector<std::uint32_t>* near, std::vector<MapRayCaster::CircleHit>* hits,
                       std::vector<HitShape>* hit_shapes) {
    const int x0 = static_cast<int>(tile % static_cast<std::size_t>(columns_in_tiles)) * kTile;
    const int y0 = static_cast<int>(tile / static_cast<std::size_t>(columns_in_tiles)) * kTile;
    const int x1 = std::min(columns, x0 + kTile), y1 = std::min(grid_rows, y0 + kTile);
    const auto cell_at = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(x); };
    bool any_covered = false;
    for (int y = y0; y < y1 && !any_covered; ++y) {
      for (int x = x0; x < x1 && !any_covered; ++x) any_covered = row_of_cell_[cell_at(x, y)] >= 0;
    }
    if (!any_covered) return;
    bool by_circle = !settings_.ray_by_ray;
    if (by_circle) {
      caster_.segments_within(space.cell_center(static_cast<std::int64_t>(cell_at(x0, y0))),
                              space.cell_center(static_cast<std::int64_t>(cell_at(x1 - 1, y1 - 1))), settings_.range_m, near);
      by_circle = near->size() <= kMostNear;
    }
    const auto headings = static_cast<std::size_t>(headings_);
    std::vector<MapRayCaster::CircleHit>& rays = *hits;
    std::vector<HitShape>& shapes = *hit_shapes;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::size_t c = cell_at(x, y);
        if (row_of_cell_[c] < 0) continue;
        const Eigen::Vector2d origin = space.cell_center(static_cast<std::int64_t>(c));
        if (by_circle) {
          caster_.first_hits_around(origin, directions, settings_.range_m, near, &rays);
        } else {
          for (std::size_t h = 0; h < headings; ++h) {
            rays[h].hit = caster_.first_hit(origin, directions[h], settings_.range_m, &rays[h].t, &rays[h].segment);
          }
        }
        for (std::size_t h = 0; h < headings; ++h) {
          if (!rays[h].hit) continue;
          shapes[h] = by_pair ? pair_shapes[h * segment_count + rays[h].segment] : shape_of(h, rays[h].segment);
        }
        Entry* row = &entries_[static_cast<std::size_t>(row_of_cell_[c]) * headings];
        for (std::size_t h = 0; h < headings; ++h) {
          // The nearest direct return, or failing one the nearest return.
          std::size_t direct = headings, any = headings, direct_k = 0, any_k = 0;
          for (std::size_t k = 0; k < ray_steps.size(); ++k) {
            std::size_t index = h + static_cast<std::size_t>(ray_steps[k]);
            if (index >= headings) index -= headings;
            const MapRayCaster::CircleHit& ray = rays[index];
            if (!ray.hit) continue;
            if (any == headings || ray.t < rays[any].t) any = index, any_k = k;
            if (shapes[index].direct && (direct == headings || ray.t < rays[direct].t)) direct = index, direct_k = k;
          }
          const std::size_t chosen = direct < headings ? direct : any;
          Entry& entry = row[h];
          if (chosen == headings) {
            entry = {kNoSurface, 0, 0};
            continue;
          }
          const HitShape& shape = shapes[chosen];
          const double t = rays[chosen].t;
          const double stored_m = shape.plane ? t * shape.cos_incidence : t;
          entry.distance = static_cast<std::uint16_t>(std::lround(std::clamp(stored_m / settings_.range_m, 0.0, 1.0) * 65534.0));
          entry.angle = shape.angle;
          entry.ray = shape.plane ? static_cast<std::uint8_t>(direct < headings ? direct_k : any_k) : kNotPlane;
        }
      }
    }
  };
  // Cells are independent: a few threads claim tiles one at a time until
  // none is left (the covered cells are not spread evenly, nor are their
  // rays equally long), each writing only its own entries, so the table is
  // the same on any machine.
  std::atomic<std::size_t> next_tile{0};
  auto fill_tiles = [&] {
    std::vector<std::uint32_t> near;
    std::vector<MapRayCaster::CircleHit> hits(static_cast<std::size_t>(headings_));
    std::vector<HitShape> hit_shapes(static_cast<std::size_t>(headings_));
    for (std::size_t tile; (tile = next_tile.fetch_add(1)) < tiles;) fill_tile(tile, &near, &hits, &hit_shapes);
  };
  const std::size_t workers = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 4);
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(fill_tiles);
  fill_tiles();
  for (std::thread& thread : threads) thread.join();
}


BeamEcho SonarConeTable::cast(double x_m, double y_m, double heading_rad) const {
  std::vector<RayHit> hits(offsets_.size());
  for (std::size_t k = 0; k < offsets_.size(); ++k) hits[k] = caster_.cast({x_m, y_m}, heading_rad + offsets_[k], settings_.range_m);
  return cone_echo(hits, settings_.reflection_limit_rad);
}

}  // namespace driftlab
