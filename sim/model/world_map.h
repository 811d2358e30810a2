// SPDX-License-Identifier: Apache-2.0
// The estimators' 2-D map of a world: every wall (plain or made by an
// artifact) and every box as a rectangle, from the same description the
// Bullet world is built from.
#pragma once

#include "estimators/map2d.h"
#include "sim/model/world_description.h"

namespace driftlab {

Map2D build_map(const WorldDescription& world);
// The rectangle of one wall: its length by its thickness, centred on the segment.
MapRectangle wall_rectangle(const Wall& wall);
MapRectangle box_rectangle(const Box& box);

}  // namespace driftlab
