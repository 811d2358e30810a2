// SPDX-License-Identifier: Apache-2.0
// The local perceptual space (§6.1): the robot's pose and a list of named
// artifacts, each available in the map frame and in the robot's frame at
// once. Only the map-frame pose is stored, so the two can never disagree:
// setting either one sets the other, and as the robot's estimate changes the
// robot-frame coordinates follow. Names are unique, so the notes'
// sfAddPoint/sfAddPointCheck pitfall (a point on the list twice, updated
// twice) cannot happen. Poses used only in a calculation (frame_change.h)
// never go on the list.
#pragma once

#include <string>
#include <vector>

#include "estimators/artifact.h"
#include "estimators/pose2.h"

namespace driftlab {

class LocalPerceptualSpace {
 public:
  explicit LocalPerceptualSpace(const Pose2& X_map_robot = {});

  const Pose2& X_map_robot() const { return X_map_robot_; }
  // The robot's estimate changed (it moved): artifacts stay where they are
  // in the map; their robot-frame coordinates follow.
  void set_robot_pose(const Pose2& X_map_robot);
  // sfMoveRobot: the robot's map pose is redefined (say, relocalized).
  // Artifacts it perceived (added in the robot frame or not anchored) keep
  // their robot-frame coordinates and move with it in the map; artifacts
  // anchored to the map (from the world file) stay put.
  void move_robot(const Pose2& X_map_robot);

  // Adds an artifact whose pose is in the map frame, or in the robot frame.
  // Throws std::invalid_argument for a name already on the list or an
  // invalid artifact.
  void add_in_map(const Artifact& artifact, bool anchored_to_map = true);
  void add_in_robot_frame(const Artifact& artifact);
  void remove(const std::string& name);
  bool contains(const std::string& name) const;
  std::vector<std::string> names() const;

  // The artifact with its pose in the map frame / in the robot frame; throws
  // std::out_of_range for an unknown name.
  Artifact in_map(const std::string& name) const;
  Artifact in_robot_frame(const std::string& name) const;
  void set_pose_in_map(const std::string& name, const Pose2& X_map_artifact);
  void set_pose_in_robot_frame(const std::string& name, const Pose2& X_robot_artifact);

 private:
  struct Entry {
    Artifact artifact;  // pose in the map frame
    bool anchored_to_map;
  };
  Entry& find(const std::string& name);
  const Entry& find(const std::string& name) const;

  Pose2 X_map_robot_;
  std::vector<Entry> entries_;
};

}  // namespace driftlab
