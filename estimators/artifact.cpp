// SPDX-License-Identifier: Apache-2.0
#include "estimators/artifact.h"

#include <cmath>

namespace driftlab {

namespace {
struct KindInfo {
  ArtifactKind kind;
  const char* name;
  bool has_width;
  bool has_length;
};
constexpr KindInfo kKinds[] = {
    {ArtifactKind::kPoint, "point", false, false},    {ArtifactKind::kWall, "wall", false, true},
    {ArtifactKind::kCorridor, "corridor", true, true}, {ArtifactKind::kLane, "lane", true, true},
    {ArtifactKind::kDoor, "door", true, false},        {ArtifactKind::kJunction, "junction", true, false},
};
const KindInfo& info(ArtifactKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k;
  }
  return kKinds[0];
}
}  // namespace

const char* artifact_kind_name(ArtifactKind kind) { return info(kind).name; }

bool parse_artifact_kind(const std::string& name, ArtifactKind* kind) {
  for (const KindInfo& k : kKinds) {
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

std::string Artifact::validate() const {
  const KindInfo& k = info(kind);
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad)) {
    return "pose must be finite";
  }
  if (k.has_width && !(std::isfinite(width_m) && width_m > 0.0)) return std::string(k.name) + " needs a width > 0";
  if (k.has_length && !(std::isfinite(length_m) && length_m > 0.0)) return std::string(k.name) + " needs a length > 0";
  if (!k.has_width && width_m != 0.0) return std::string("a ") + k.name + " has no width";
  if (!k.has_length && length_m != 0.0) return std::string("a ") + k.name + " has no length";
  return {};
}

std::array<double, 2> Artifact::headings_rad() const {
  if (kind == ArtifactKind::kCorridor || kind == ArtifactKind::kLane) {
    return {pose.theta_rad, wrap_angle(pose.theta_rad + M_PI)};
  }
  return {pose.theta_rad, pose.theta_rad};
}

}  // namespace driftlab
