// SPDX-License-Identifier: Apache-2.0
#include "estimators/local_perceptual_space.h"

#include <stdexcept>

#include "estimators/frame_change.h"

namespace driftlab {

LocalPerceptualSpace::LocalPerceptualSpace(const Pose2& X_map_robot) : X_map_robot_(X_map_robot) {}

void LocalPerceptualSpace::set_robot_pose(const Pose2& X_map_robot) { X_map_robot_ = X_map_robot; }

void LocalPerceptualSpace::move_robot(const Pose2& X_map_robot) {
  for (Entry& entry : entries_) {
    if (entry.anchored_to_map) continue;
    const Pose2 X_robot_artifact = map_to_robot(X_map_robot_, entry.artifact.pose);
    entry.artifact.pose = robot_to_map(X_map_robot, X_robot_artifact);
  }
  X_map_robot_ = X_map_robot;
}

void LocalPerceptualSpace::add_in_map(const Artifact& artifact, bool anchored_to_map) {
  if (contains(artifact.name)) throw std::invalid_argument("artifact '" + artifact.name + "' is already on the list");
  const std::string problem = artifact.validate();
  if (!problem.empty()) throw std::invalid_argument("artifact '" + artifact.name + "': " + problem);
  entries_.push_back({artifact, anchored_to_map});
}

void LocalPerceptualSpace::add_in_robot_frame(const Artifact& artifact) {
  Artifact in_map_frame = artifact;
  in_map_frame.pose = robot_to_map(X_map_robot_, artifact.pose);
  add_in_map(in_map_frame, /*anchored_to_map=*/false);
}

void LocalPerceptualSpace::remove(const std::string& name) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->artifact.name == name) {
      entries_.erase(it);
      return;
    }
  }
  throw std::out_of_range("no artifact '" + name + "' on the list");
}

bool LocalPerceptualSpace::contains(const std::string& name) const {
  for (const Entry& entry : entries_) {
    if (entry.artifact.name == name) return true;
  }
  return false;
}

std::vector<std::string> LocalPerceptualSpace::names() const {
  std::vector<std::string> out;
  for (const Entry& entry : entries_) out.push_back(entry.artifact.name);
  return out;
}

LocalPerceptualSpace::Entry& LocalPerceptualSpace::find(const std::string& name) {
  for (Entry& entry : entries_) {
    if (entry.artifact.name == name) return entry;
  }
  throw std::out_of_range("no artifact '" + name + "' on the list");
}

const LocalPerceptualSpace::Entry& LocalPerceptualSpace::find(const std::string& name) const {
  return const_cast<LocalPerceptualSpace*>(this)->find(name);
}

Artifact LocalPerceptualSpace::in_map(const std::string& name) const { return find(name).artifact; }

Artifact LocalPerceptualSpace::in_robot_frame(const std::string& name) const {
  Artifact artifact = find(name).artifact;
  artifact.pose = map_to_robot(X_map_robot_, artifact.pose);
  return artifact;
}

void LocalPerceptualSpace::set_pose_in_map(const std::string& name, const Pose2& X_map_artifact) {
  find(name).artifact.pose = X_map_artifact;
}

void LocalPerceptualSpace::set_pose_in_robot_frame(const std::string& name, const Pose2& X_robot_artifact) {
  find(name).artifact.pose = robot_to_map(X_map_robot_, X_robot_artifact);
}

}  // namespace driftlab
