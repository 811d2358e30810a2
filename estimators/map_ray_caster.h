// SPDX-License-Identifier: Apache-2.0
// Ray casting in the 2-D map: the distance along a ray to the first surface
// and the incidence angle there, as a range sensor model needs them (§5.4's
// d and φ). Two methods answer the same question: a reference that tests
// every segment, and a grid of cells holding the segments whose bounding
// boxes touch each, walked by Amanatides and Woo's DDA, which tests only the
// segments of the cells the ray passes. Both are exact; `driftlab bench`
// measures them. On office.yaml (132 segments, 8 m rays) the grid walk did
// 4.4, 4.8, 5.7 and 6.1 million rays a second with 0.1, 0.25, 0.5 and 1 m
// cells, against 1.2 million for every segment: 0.5 m is the default. A
// third answers the grid walk's question for a whole circle of rays from
// one point, bit for bit, for the sonar cone table: on office.yaml, 72
// rays of 5 m from random points, 17.1 million rays a second against 7.0
// ray by ray (`driftlab bench scenarios/office_global.yaml`).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimators/map2d.h"

namespace driftlab {

struct RayHit {
  bool hit = false;            // false: nothing within the range
  double distance_m = 0.0;     // to the hit, or the range when nothing was hit
  double incidence_rad = 0.0;  // between the ray and the surface normal, in [0, π/2]
  double normal_rad = 0.0;     // direction of the surface normal on the ray's side (map frame)
};

class MapRayCaster {
 public:
  explicit MapRayCaster(const Map2D& map, double cell_m = 0.5);

  // The first surface along the ray from `origin_m` at `angle_rad` (map frame) within `range_m`.
  RayHit cast(const Eigen::Vector2d& origin_m, double angle_rad, double range_m) const;
  // The same by testing every segment: the reference for tests and the bench.
  RayHit cast_every_segment(const Eigen::Vector2d& origin_m, double angle_rad, double range_m) const;

  // The same for a unit `direction`, as the hit's distance and segment index
  // (false when nothing lies within range): for callers that cast many rays
  // and need the incidence of only some.
  bool first_hit(const Eigen::Vector2d& origin_m, const Eigen::Vector2d& direction, double range_m, double* t_hit,
                 std::uint32_t* segment) const;
  // The RayHit of a first_hit() answer.
  RayHit make_hit(const Eigen::Vector2d& direction, double t, std::uint32_t segment) const;

  // first_hit() of a whole circle of rays from one origin: `circle` is
  // circle_directions(n), ray k at k·2π/n, and hits[k] is what first_hit()
  // answers for it, bit for bit. For a caller that casts every heading from
  // many points (a cone table): each segment within range is met only by
  // the rays its angle as seen from the origin spans, instead of a grid walk
  // a ray. `candidates` (segment indices, any order; null for all) must hold
  // every segment within range of the origin: segments_within() of a box
  // round it. A ray whose answer could turn on the walk's cells (two hits
  // within rounding of each other, a hit within rounding of a segment's end
  // or of the range) is cast by first_hit() itself, so ties fall the same way.
  struct CircleHit {
    bool hit = false;
    double t = 0.0;  // along the ray, when hit
    std::uint32_t segment = 0;
  };
  static std::vector<Eigen::Vector2d> circle_directions(int n);
  void first_hits_around(const Eigen::Vector2d& origin_m, const std::vector<Eigen::Vector2d>& circle, double range_m,
                         const std::vector<std::uint32_t>* candidates, std::vector<CircleHit>* hits) const;
  // The segments whose bounding boxes come within range_m of the box
  // [lo_m, hi_m], in index order: every segment within range of a point in it.
  void segments_within(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m, double range_m,
                       std::vector<std::uint32_t>* segments) const;
  std::size_t segment_count() const { return segments_.size(); }
  const std::vector<Segment2>& segments() const { return segments_; }

 private:
  // Nearest hit of the ray among `candidates`, with t in [t_min, t_max].
  bool nearest(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, const std::uint32_t* candidates,
               std::size_t count, double t_max, double* t_hit, std::uint32_t* which) const;

  std::vector<Segment2> segments_;
  Eigen::Vector2d grid_min_m_ = Eigen::Vector2d::Zero();
  double cell_m_;
  int columns_ = 0, rows_ = 0;
  std::vector<std::uint32_t> cell_start_;     // CSR: the segments of cell c are
  std::vector<std::uint32_t> cell_segments_;  // cell_segments_[cell_start_[c] .. cell_start_[c + 1])
};

}  // namespace driftlab
