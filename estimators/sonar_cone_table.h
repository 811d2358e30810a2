// SPDX-License-Identifier: Apache-2.0
// The sonar cone's (d, φ) of §5.4 precomputed, for localization's sensor
// update: a filter with thousands of samples asks for the same cones over
// and over, and a lookup is 20 to 40 times faster than casting the cone's
// seven rays (RangeLibc's lookup-table idea, here for a whole cone).
//
// For every cell of a FreeSpace grid it covers (below) and every beam
// heading on a fixed step, the table holds cone_echo() of the cone from the
// cell's centre, cast once with the grid ray caster: which ray of the cone
// returned, the surface's normal n and its distance D from the cell centre
// along n. A lookup takes the nearest heading's entry and meets that plane
// again from the pose itself, with the pose's own heading: φ is the ray's
// angle to −n, d = (D + δ·n) / cos φ for the offset δ from the cell centre.
// That is exact while the same ray meets the same plane; it differs from
// casting where a nearer edge enters the cone or another ray returns first.
// Beyond 60° of incidence (a multi-reflection, where 1/cos φ grows unstable)
// the entry holds d and φ instead, moved by δ along the beam. The cone's
// rays are those of cone_ray_offsets(), each put on the nearest heading of
// the table.
//
// The table covers the enclosed cells and their neighbours outside obstacles
// (for a sonar pressed against a wall); elsewhere echo() casts exactly and
// lookup() reports a pose no robot can have.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "estimators/free_space.h"
#include "estimators/map2d.h"
#include "estimators/map_ray_caster.h"
#include "estimators/sonar_beam.h"

namespace driftlab {

struct SonarConeTableSettings {
  double range_m = 5.0;                              // rays reach this far
  double cone_half_angle_rad = 0.2617993877991494;   // 15°
  int rays_per_cone = 7;
  double reflection_limit_rad = 0.2617993877991494;  // cone_echo()'s limit
  double heading_step_rad = 0.08726646259971647;     // 5°: the 7-ray cone's own spacing
  // Cast every ray by its own grid walk instead of each cell's circle at
  // once: the same table, slower; the reference the circle is tested against.
  bool ray_by_ray = false;
};

class SonarConeTable {
 public:
  // Casts every cone of the table, a whole circle of rays from each cell
  // centre at once (MapRayCaster::first_hits_around): 0.06 s on two cores
  // for the office at 10 cm (`driftlab bench`). Keeps neither the map nor
  // the free space: it copies the grid's geometry.
  SonarConeTable(const Map2D& map, const FreeSpace& space, const SonarConeTableSettings& settings);
  // The same table, shared: a process builds it once and hands the same one
  // out while the same walls, free space and settings come again (a sweep's
  // worker runs seed after seed on one map). It keeps the last table it
  // built and no other; forget_shared() lets that one go, for a caller that
  // times a build.
  static std::shared_ptr<const SonarConeTable> shared(const Map2D& map, const FreeSpace& space,
                                                      const SonarConeTableSettings& settings);
  static void forget_shared();

  // The cone from a sonar at (x, y) pointing along `heading_rad` (map frame);
  // the second form takes the heading's cosine and sine already computed.
  BeamEcho echo(double x_m, double y_m, double heading_rad) const {
    return echo(x_m, y_m, heading_rad, std::cos(heading_rad), std::sin(heading_rad));
  }
  BeamEcho echo(double x_m, double y_m, double heading_rad, double cos_heading, double sin_heading) const {
    BeamEcho looked_up;
    return lookup(x_m, y_m, heading_rad, cos_heading, sin_heading, &looked_up) ? looked_up : cast(x_m, y_m, heading_rad);
  }
  // The table alone: false (and `echo` untouched) where it has no cell, that
  // is outside the map's enclosed space, where no robot can be.
  bool lookup(double x_m, double y_m, double heading_rad, double cos_heading, double sin_heading, BeamEcho* echo) const {
    Place place;
    if (!locate(x_m, y_m, heading_rad, &place)) return false;
    resolve(place, heading_rad, cos_heading, sin_heading, echo);
    return true;
  }

  // lookup() in two halves, so that a filter can locate the entries of many
  // samples and prefetch them before it reads the first: each entry is a
  // random load from a table of megabytes, and waiting for them one at a
  // time is most of a spread set's update. Inline: the update's inner loop.
  struct Place {
    std::size_t entry = 0;
    double offset_x_m = 0.0, offset_y_m = 0.0;  // from the cell's centre
  };
  bool locate(double x_m, double y_m, double heading_rad, Place* place) const {
    // The cell, and the pose's offset from its centre, without a division.
    const double fx = (x_m - grid_origin_x_m_) * inverse_cell_m_, fy = (y_m - grid_origin_y_m_) * inverse_cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return false;
    const auto ix = static_cast<std::size_t>(fx), iy = static_cast<std::size_t>(fy);
    const std::int32_t row = row_of_cell_[iy * static_cast<std::size_t>(columns_) + ix];
    if (row < 0) return false;
    // The nearest heading: heading_rad is a sample's (-π, π] plus a mount's,
    // within ±3π, so h starts in [0, 8·headings) and three conditional
    // subtractions (no loop, no division) bring it round the circle.
    const auto headings = static_cast<std::size_t>(headings_);
    auto h = static_cast<std::size_t>(heading_rad * inverse_heading_step_ + 0.5 + 4.0 * headings_);
    h = h >= 4 * headings ? h - 4 * headings : h;
    h = h >= 2 * headings ? h - 2 * headings : h;
    h = h >= headings ? h - headings : h;
    place->entry = static_cast<std::size_t>(row) * headings + h;
    place->offset_x_m = (fx - static_cast<double>(ix) - 0.5) * cell_m_;
    place->offset_y_m = (fy - static_cast<double>(iy) - 0.5) * cell_m_;
    return true;
  }
  void prefetch(const Place& place) const { __builtin_prefetch(&entries_[place.entry]); }
  // Both of an entry's kinds are worked out and one is kept: no branch on
  // the entry, whose kind and surface vary from sample to sample.
  void resolve(const Place& place, double heading_rad, double cos_heading, double sin_heading, BeamEcho* echo) const {
    const Entry entry = entries_[place.entry];
    const bool surface = entry.distance != kNoSurface;
    const bool plane = !(entry.ray & kNotPlane);
    const double stored_m = entry.distance * distance_unit_m_;
    // A plane: the returning ray at the pose's own heading, u, against the
    // plane's normal n (facing the sonar): cos φ = −u·n, d = (D + δ·n) / cos φ.
    // Within half the table's heading step of its entry, φ stays under 62.5°.
    const unsigned ray = entry.ray & (kNotPlane - 1u);
    const double nx = normal_cos_sin_[2u * entry.angle], ny = normal_cos_sin_[2u * entry.angle + 1];
    const double ray_cos = ray_cos_sin_[2u * ray], ray_sin = ray_cos_sin_[2u * ray + 1];
    const double ux = cos_heading * ray_cos - sin_heading * ray_sin, uy = sin_heading * ray_cos + cos_heading * ray_sin;
    const double cos_incidence = plane && surface ? -(ux * nx + uy * ny) : 1.0;
    const double plane_m = (stored_m + place.offset_x_m * nx + place.offset_y_m * ny) / cos_incidence;
    // φ wrapped into [−π, π] by the nearest whole turn (the 1.5·2^52 shift rounds).
    const double angle_rad = heading_rad + offsets_[ray] - entry.angle * (2.0 * M_PI / 256.0) - M_PI;
    const double turns = (angle_rad * (0.5 / M_PI) + 6755399441055744.0) - 6755399441055744.0;
    const double plane_incidence = std::abs(angle_rad - turns * (2.0 * M_PI));
    // Otherwise d and φ themselves, d moved by δ along the beam.
    const double other_m = stored_m - (place.offset_x_m * cos_heading + place.offset_y_m * sin_heading);
    const double other_incidence = entry.angle * (0.5 * M_PI / 255.0);
    echo->surface = surface;
    echo->distance_m = surface ? std::max(0.0, plane ? plane_m : other_m) : 0.0;
    echo->incidence_rad = surface ? (plane ? plane_incidence : other_incidence) : 0.0;
    echo->normal_rad = surface && plane ? entry.angle * (2.0 * M_PI / 256.0) : 0.0;
  }
  // The table's row for the cell holding (x, y), and one past the last row
  // where the table has no cell: a key that puts samples in the table's order.
  std::uint32_t row_key(double x_m, double y_m) const {
    const double fx = (x_m - grid_origin_x_m_) * inverse_cell_m_, fy = (y_m - grid_origin_y_m_) * inverse_cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < columns_ && fy < rows_)) return row_count_;
    const std::int32_t row =
        row_of_cell_[static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(fx)];
    return row < 0 ? row_count_ : static_cast<std::uint32_t>(row);
  }
  std::uint32_t row_count() const { return row_count_; }
  // The same, always by casting the cone's rays: the reference the table is tested against.
  BeamEcho cast(double x_m, double y_m, double heading_rad) const;

  int heading_count() const { return headings_; }
  std::size_t entry_count() const { return entries_.size(); }
  std::size_t memory_bytes() const { return entries_.size() * sizeof(Entry) + row_of_cell_.size() * sizeof(std::int32_t); }

 private:
  struct Entry {
    std::uint16_t distance;  // D (plane) or d, / range · 65534; kNoSurface when no ray hit
    std::uint8_t angle;      // plane: n's direction, 256 steps round the circle; else φ / (π/2) · 255
    std::uint8_t ray;        // the returning ray's index, | kNotPlane when the entry holds d and φ
  };
  static constexpr std::uint8_t kNotPlane = 0x80;
  static constexpr double kPlaneLimit_rad = 1.0471975511965976;  // 60°
  static constexpr std::uint16_t kNoSurface = 65535;
  // The cells the table covers, by the free space's cell index.
  static std::vector<bool> covered_cells(const FreeSpace& space);
  // The constructor with covered_cells(space) already worked out (shared()
  // has them for its key).
  SonarConeTable(const Map2D& map, const FreeSpace& space, const SonarConeTableSettings& settings,
                 const std::vector<bool>& covered);

  SonarConeTableSettings settings_;
  MapRayCaster caster_;
  std::vector<double> offsets_;        // the cone's rays, off its axis
  int headings_ = 0;
  double heading_step_rad_ = 0.0, inverse_heading_step_ = 0.0;
  double distance_unit_m_ = 0.0;
  // The free-space grid's geometry, copied for the lookup's arithmetic.
  int columns_ = 0, rows_ = 0;
  std::uint32_t row_count_ = 0;  // cells in the table
  double cell_m_ = 0.0, inverse_cell_m_ = 0.0, grid_origin_x_m_ = 0.0, grid_origin_y_m_ = 0.0;
  std::array<double, 512> normal_cos_sin_{};  // n's (cos, sin) by its code
  std::vector<double> ray_cos_sin_;           // each cone ray's offset as (cos, sin)
  std::vector<std::int32_t> row_of_cell_;  // -1 for cells not in the table
  std::vector<Entry> entries_;             // row · headings + heading
};

}  // namespace driftlab
