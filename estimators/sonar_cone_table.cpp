// SPDX-License-Identifier: Apache-2.0
#include "estimators/sonar_cone_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace driftlab {

SonarConeTable::SonarConeTable(const Map2D& map, const FreeSpace& space, const SonarConeTableSettings& settings)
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
  std::vector<int> ray_index_offsets;
  for (double offset : offsets_) ray_index_offsets.push_back(static_cast<int>(std::lround(offset / heading_step_rad_)));
  const std::size_t cells = static_cast<std::size_t>(space.columns()) * static_cast<std::size_t>(space.rows());
  row_of_cell_.assign(cells, -1);
  std::int32_t rows = 0;
  // The enclosed cells and, for a sonar right up against a wall, their
  // neighbours that are not inside an obstacle.
  const int columns = space.columns(), grid_rows = space.rows();
  for (std::size_t c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::int64_t>(c);
    bool covered = space.enclosed(cell);
    if (!covered && !space.solid(cell)) {
      const int x = static_cast<int>(cell % columns), y = static_cast<int>(cell / columns);
      for (int dy = -1; dy <= 1 && !covered; ++dy) {
        for (int dx = -1; dx <= 1 && !covered; ++dx) {
          const int nx = x + dx, ny = y + dy;
          covered = nx >= 0 && ny >= 0 && nx < columns && ny < grid_rows &&
                    space.enclosed(static_cast<std::int64_t>(ny) * columns + nx);
        }
      }
    }
    if (covered) row_of_cell_[c] = rows++;
  }
  row_count_ = static_cast<std::uint32_t>(rows);
  entries_.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(headings_));
  // cone_echo()'s choice, made on first_hit()'s bare answers: a ray returns
  // directly when |cos φ| = |direction × edge| reaches cos(limit), and only
  // the chosen ray's incidence and normal are worked out.
  struct BareRay {
    bool hit = false;
    double t = 0.0;
    std::uint32_t segment = 0;
    bool direct = false;
  };
  std::vector<Eigen::Vector2d> directions, edges;
  for (int h = 0; h < headings_; ++h) directions.emplace_back(std::cos(h * heading_step_rad_), std::sin(h * heading_step_rad_));
  for (const Segment2& segment : caster_.segments()) edges.push_back((segment.to_m - segment.from_m).normalized());
  const double cos_limit = std::cos(settings_.reflection_limit_rad);
  auto fill_cells = [&](std::size_t first, std::size_t last) {
    std::vector<BareRay> rays(static_cast<std::size_t>(headings_));
    for (std::size_t c = first; c < last; ++c) {
      if (row_of_cell_[c] < 0) continue;
      const Eigen::Vector2d origin = space.cell_center(static_cast<std::int64_t>(c));
      for (int h = 0; h < headings_; ++h) {
        BareRay& ray = rays[static_cast<std::size_t>(h)];
        const Eigen::Vector2d& u = directions[static_cast<std::size_t>(h)];
        ray.hit = caster_.first_hit(origin, u, settings_.range_m, &ray.t, &ray.segment);
        if (ray.hit) {
          const Eigen::Vector2d& e = edges[ray.segment];
          ray.direct = std::abs(u.x() * e.y() - u.y() * e.x()) >= cos_limit;
        }
      }
      Entry* row = &entries_[static_cast<std::size_t>(row_of_cell_[c]) * static_cast<std::size_t>(headings_)];
      for (int h = 0; h < headings_; ++h) {
        int direct = -1, any = -1;
        std::size_t direct_k = 0, any_k = 0;
        for (std::size_t k = 0; k < offsets_.size(); ++k) {
          int index = (h + ray_index_offsets[k]) % headings_;
          if (index < 0) index += headings_;
          const BareRay& ray = rays[static_cast<std::size_t>(index)];
          if (!ray.hit) continue;
          if (any < 0 || ray.t < rays[static_cast<std::size_t>(any)].t) any = index, any_k = k;
          if (ray.direct && (direct < 0 || ray.t < rays[static_cast<std::size_t>(direct)].t)) direct = index, direct_k = k;
        }
        const int chosen = direct >= 0 ? direct : any;
        const std::size_t returning = direct >= 0 ? direct_k : any_k;
        BeamEcho echo;
        if (chosen >= 0) {
          const BareRay& ray = rays[static_cast<std::size_t>(chosen)];
          const RayHit hit = caster_.make_hit(directions[static_cast<std::size_t>(chosen)], ray.t, ray.segment);
          echo = {true, hit.distance_m, hit.incidence_rad, hit.normal_rad};
        }
        Entry& entry = row[h];
        if (!echo.surface) {
          entry = {kNoSurface, 0, 0};
          continue;
        }
        auto quantized_range = [&](double value_m) {
          return static_cast<std::uint16_t>(std::lround(std::clamp(value_m / settings_.range_m, 0.0, 1.0) * 65534.0));
        };
        if (echo.incidence_rad <= kPlaneLimit_rad) {
          long normal = std::lround(echo.normal_rad / (2.0 * M_PI) * 256.0) % 256;
          if (normal < 0) normal += 256;
          entry.distance = quantized_range(echo.distance_m * std::cos(echo.incidence_rad));
          entry.angle = static_cast<std::uint8_t>(normal);
          entry.ray = static_cast<std::uint8_t>(returning);
        } else {
          entry.distance = quantized_range(echo.distance_m);
          entry.angle = static_cast<std::uint8_t>(std::lround(std::min(1.0, echo.incidence_rad / (0.5 * M_PI)) * 255.0));
          entry.ray = kNotPlane;
        }
      }
    }
  };
  // Cells are independent: a few threads claim runs of 256 cells at a time
  // until none is left (the covered cells are not spread evenly, nor are
  // their rays equally long), each writing only its own entries, so the
  // table is the same on any machine.
  constexpr std::size_t kRun = 256;
  std::atomic<std::size_t> next_run{0};
  auto fill_runs = [&] {
    for (std::size_t first; (first = next_run.fetch_add(kRun)) < cells;) fill_cells(first, std::min(cells, first + kRun));
  };
  const std::size_t workers = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 4);
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(fill_runs);
  fill_runs();
  for (std::thread& thread : threads) thread.join();
}


BeamEcho SonarConeTable::cast(double x_m, double y_m, double heading_rad) const {
  std::vector<RayHit> hits(offsets_.size());
  for (std::size_t k = 0; k < offsets_.size(); ++k) hits[k] = caster_.cast({x_m, y_m}, heading_rad + offsets_[k], settings_.range_m);
  return cone_echo(hits, settings_.reflection_limit_rad);
}

}  // namespace driftlab
