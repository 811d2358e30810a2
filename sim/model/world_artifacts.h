// SPDX-License-Identifier: Apache-2.0
// Walls from a world's artifacts (§6.1.2): a corridor is two side walls along
// its length, a junction a square whose sides are walls, a wall artifact one
// wall; doors cut openings in any wall whose centre line passes within 5 cm
// of the door's centre. Walls are removed where they lie strictly inside a
// corridor (another corridor crossing it) and where they lie inside or on the
// edge of a junction (the junction's own sides replace them), so corridors
// meeting at a junction open into it. The result joins the world's plain
// walls, from which both the Bullet world and the 2-D map are built.
#pragma once

#include <vector>

#include "estimators/artifact.h"
#include "sim/model/world_description.h"

namespace driftlab {

// Thickness and height of the walls an artifact makes.
struct ArtifactWallStyle {
  double thickness_m = 0.1;
  double height_m = 0.6;
};

// The walls the artifacts make, with every opening cut, and the world's own
// walls with the doors' openings cut as well.
std::vector<Wall> walls_with_artifacts(const std::vector<Wall>& plain_walls, const std::vector<Artifact>& artifacts,
                                       const ArtifactWallStyle& style);

}  // namespace driftlab
