// SPDX-License-Identifier: Apache-2.0
// Artifacts of the local perceptual space (§6.1.2, Table 6-4): named objects
// with a pose at their centre, oriented along their length, and the extent
// their kind carries. All in SI.
#pragma once

#include <array>
#include <string>

#include "estimators/pose2.h"

namespace driftlab {

enum class ArtifactKind { kPoint, kWall, kCorridor, kLane, kDoor, kJunction };

// "point", "wall", "corridor", "lane", "door", "junction"; parse returns false for other names.
const char* artifact_kind_name(ArtifactKind kind);
bool parse_artifact_kind(const std::string& name, ArtifactKind* kind);

struct Artifact {
  std::string name;
  ArtifactKind kind = ArtifactKind::kPoint;
  Pose2 pose;            // in the frame it is given in (map or robot)
  double width_m = 0.0;  // corridor, lane, door, junction
  double length_m = 0.0; // wall, corridor, lane

  // Empty when the kind's extents are finite and > 0 (and unused ones zero),
  // else a message naming the field.
  std::string validate() const;
  // Corridors and lanes are symmetric under a half turn: both headings along
  // them, the pose's own first. Other kinds give their heading twice.
  std::array<double, 2> headings_rad() const;
};

}  // namespace driftlab
