// SPDX-License-Identifier: Apache-2.0
// What one sonar cone sees (§5.4's d and φ), from several rays across it:
// the echo comes from the nearest surface that returns it. A ray whose
// incidence is within the reflection limit returns directly; the nearest
// such ray gives (d, φ). When no ray returns directly, the pulse reflects
// away and can only come back late (a multi-reflection), counted from the
// nearest surface of all. Shared by the simulator's sonar (rays from Bullet)
// and localization (rays from the map), so both read the cone the same way.
#pragma once

#include <cstddef>
#include <vector>

#include "estimators/map_ray_caster.h"

namespace driftlab {

struct BeamEcho {
  bool surface = false;       // some ray hit something within range
  double distance_m = 0.0;    // d
  double incidence_rad = 0.0; // φ: within the limit for a direct return, beyond it otherwise
  double normal_rad = 0.0;    // that surface's normal, facing the sonar (map frame)
};

// `returning`, if given, receives the index of the ray that gave the echo.
BeamEcho cone_echo(const std::vector<RayHit>& rays, double reflection_limit_rad, std::size_t* returning = nullptr);

// Offsets of `count` rays spread evenly across a cone of the given half-angle
// (one ray on the axis when count is 1).
std::vector<double> cone_ray_offsets(double half_angle_rad, int count);

}  // namespace driftlab
