// SPDX-License-Identifier: Apache-2.0
#include "sim/model/world_artifacts.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Core>

namespace driftlab {

namespace {

using Interval = std::pair<double, double>;  // of the segment parameter t in [0, 1]

constexpr double kTolerance_m = 1e-6;
constexpr double kDoorReach_m = 0.05;
constexpr double kShortestPiece_m = 1e-3;

struct Candidate {
  Wall wall;
  int owner = -1;  // index of the junction that made it, else −1
};

struct Region {
  Eigen::Vector2d center;
  Eigen::Vector2d u;  // unit along the length
  double half_length = 0.0, half_width = 0.0;
  bool closed = false;  // junction: its edge counts as inside
  int junction = -1;
};

Eigen::Vector2d vec(const std::array<double, 2>& a) { return {a[0], a[1]}; }

// Narrows `range` to where p(t) = a + t·d has |n·(p − c)| < h. Crossing
// segments are cut exactly at the edge; a segment parallel to the edge (to
// 1 µm) is inside when strictly within it, or, for a closed region, on it too.
bool slab(const Eigen::Vector2d& a, const Eigen::Vector2d& d, const Eigen::Vector2d& c, const Eigen::Vector2d& n,
          double h, bool closed, Interval* range) {
  const double p0 = n.dot(a - c), dp = n.dot(d);
  // Parallel to the edge to within the tolerance over the segment's length:
  // an artifact's yaw written to 7 digits (1.5707963) must not tilt a wall
  // lying on the edge across it.
  if (std::abs(dp) < kTolerance_m) {
    return std::abs(p0 + 0.5 * dp) < (closed ? h + kTolerance_m : h - kTolerance_m);
  }
  double t0 = (-h - p0) / dp, t1 = (h - p0) / dp;
  if (t0 > t1) std::swap(t0, t1);
  range->first = std::max(range->first, t0);
  range->second = std::min(range->second, t1);
  return range->first < range->second;
}

std::vector<Interval> subtract(const std::vector<Interval>& keep, const Interval& cut) {
  std::vector<Interval> out;
  for (const Interval& k : keep) {
    if (cut.second <= k.first || cut.first >= k.second) {
      out.push_back(k);
      continue;
    }
    if (cut.first > k.first) out.push_back({k.first, cut.first});
    if (cut.second < k.second) out.push_back({cut.second, k.second});
  }
  return out;
}

Wall segment(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const ArtifactWallStyle& style) {
  return {{from.x(), from.y()}, {to.x(), to.y()}, style.thickness_m, style.height_m};
}

}  // namespace

std::vector<Wall> walls_with_artifacts(const std::vector<Wall>& plain_walls, const std::vector<Artifact>& artifacts,
                                       const ArtifactWallStyle& style) {
  std::vector<Candidate> candidates;
  for (const Wall& wall : plain_walls) candidates.push_back({wall, -1});
  std::vector<Region> regions;
  std::vector<const Artifact*> doors;
  for (std::size_t i = 0; i < artifacts.size(); ++i) {
    const Artifact& a = artifacts[i];
    const Eigen::Vector2d c(a.pose.x_m, a.pose.y_m);
    const Eigen::Vector2d u(std::cos(a.pose.theta_rad), std::sin(a.pose.theta_rad)), v(-u.y(), u.x());
    switch (a.kind) {
      case ArtifactKind::kWall:
        candidates.push_back({segment(c - 0.5 * a.length_m * u, c + 0.5 * a.length_m * u, style), -1});
        break;
      case ArtifactKind::kCorridor:
        for (const double side : {-1.0, 1.0}) {
          const Eigen::Vector2d offset = side * 0.5 * a.width_m * v;
          candidates.push_back({segment(c + offset - 0.5 * a.length_m * u, c + offset + 0.5 * a.length_m * u, style), -1});
        }
        regions.push_back({c, u, 0.5 * a.length_m, 0.5 * a.width_m, false, -1});
        break;
      case ArtifactKind::kJunction: {
        const double h = 0.5 * a.width_m;
        const Eigen::Vector2d corners[4] = {c + h * u + h * v, c - h * u + h * v, c - h * u - h * v, c + h * u - h * v};
        for (int k = 0; k < 4; ++k) candidates.push_back({segment(corners[k], corners[(k + 1) % 4], style), static_cast<int>(i)});
        regions.push_back({c, u, h, h, true, static_cast<int>(i)});
        break;
      }
      case ArtifactKind::kDoor:
        doors.push_back(&a);
        break;
      case ArtifactKind::kPoint:
      case ArtifactKind::kLane:
        break;  // no geometry
    }
  }

  std::vector<Wall> out;
  for (const Candidate& candidate : candidates) {
    const Eigen::Vector2d a = vec(candidate.wall.from_m), d = vec(candidate.wall.to_m) - a;
    const double length = d.norm();
    std::vector<Interval> keep = {{0.0, 1.0}};
    for (const Region& r : regions) {
      if (candidate.owner >= 0 && candidate.owner == r.junction) continue;
      Interval inside{0.0, 1.0};
      const Eigen::Vector2d n(-r.u.y(), r.u.x());
      if (slab(a, d, r.center, r.u, r.half_length, r.closed, &inside) &&
          slab(a, d, r.center, n, r.half_width, r.closed, &inside)) {
        keep = subtract(keep, inside);
      }
    }
    for (const Artifact* door : doors) {
      const Eigen::Vector2d p(door->pose.x_m, door->pose.y_m);
      const double t = (p - a).dot(d) / (length * length);
      const Eigen::Vector2d closest = a + std::clamp(t, 0.0, 1.0) * d;
      if ((p - closest).norm() > kDoorReach_m) continue;
      const double half = 0.5 * door->width_m / length;
      keep = subtract(keep, {t - half, t + half});
    }
    for (const Interval& piece : keep) {
      if ((piece.second - piece.first) * length < kShortestPiece_m) continue;
      Wall wall = candidate.wall;
      const Eigen::Vector2d from = a + piece.first * d, to = a + piece.second * d;
      wall.from_m = {from.x(), from.y()};
      wall.to_m = {to.x(), to.y()};
      out.push_back(wall);
    }
  }
  return out;
}

}  // namespace driftlab
