// SPDX-License-Identifier: Apache-2.0
// A scenario's command script: a list of timed commands to the controller's
// two channels (§1.2.3). Each entry fires either at an absolute time (`at`) or
// once the motion it follows has finished (`after: previous`), optionally
// `delay` seconds later. Entries fire strictly in order.
//
// A `goto` entry drives to a goal pose (an artifact's pose composed with an
// offset in its frame, §6.1.4) with the same channels, steering on an
// estimated pose: turn towards the goal, move the distance to it, turn to the
// goal's heading, each leg computed from the estimate when it starts. Later
// entries wait until the goal is reached.
//
// A script may repeat (`repeat_commands: {from: K}`): once its last entry has
// been issued, entry K follows it again, and so on to the end of the run.
// Every entry from K on is `after: previous`, so the loop is paced by the
// robot's motion, not the clock.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "estimators/pose2.h"

#include "sim/config/config_error.h"
#include "sim/physics/drive_controller.h"

namespace driftlab {

struct TranslationCommand {
  enum class Kind { kSpeed, kMove };
  Kind kind = Kind::kSpeed;
  double value = 0.0;  // m/s or m
};

struct RotationCommand {
  enum class Kind { kRotate, kTurn, kTurnTo };
  Kind kind = Kind::kRotate;
  double value = 0.0;  // rad/s or rad
};

struct GotoCommand {
  std::string artifact;
  Pose2 X_artifact_goal;  // the offset, in the artifact's frame
  Pose2 X_map_goal;       // resolved against the world's artifact
  std::string estimator;  // whose estimate steers; empty: the controller's own odometry
};

struct ScriptCommand {
  enum class Trigger { kAtTime, kAfterPrevious };
  Trigger trigger = Trigger::kAtTime;
  double at_s = 0.0;     // with kAtTime
  double delay_s = 0.0;  // added to the trigger's moment
  std::optional<TranslationCommand> translation;
  std::optional<RotationCommand> rotation;
  std::optional<GotoCommand> go_to;
  SourcePosition where;  // the entry in the scenario file
};

// The estimated X_map_base of the named estimator ("" for the controller's odometry).
using PoseSource = std::function<Pose2(const std::string& estimator)>;

class CommandScript {
 public:
  // `repeat_from`: the entry the script goes back to after its last (none: it ends).
  explicit CommandScript(std::vector<ScriptCommand> commands, std::optional<std::size_t> repeat_from = {});

  // Issues to `controller` every command that is due at time t, and drives an
  // active goto through its legs. Call once per control period, before
  // DriveController::update. Returns the index of the goto entry whose goal
  // was reached during this call, if any.
  std::optional<std::size_t> advance(double t_s, DriveController& controller, const PoseSource& estimate = {});
  bool finished() const { return !repeat_from_ && next_ == commands_.size() && !active_goto_; }
  std::size_t issued() const { return next_; }
  std::size_t repeats() const { return repeats_; }  // times the script went back to repeat_from
  const std::vector<ScriptCommand>& commands() const { return commands_; }

 private:
  enum class GotoLeg { kAim, kDrive, kFace };
  // Issues the leg of the active goto, computed from the estimate now.
  void begin_goto_leg(GotoLeg leg, DriveController& controller, const PoseSource& estimate);

  std::vector<ScriptCommand> commands_;
  std::optional<std::size_t> repeat_from_;
  std::size_t repeats_ = 0;
  std::size_t next_ = 0;
  std::optional<double> previous_done_at_s_;  // when the last issued motion finished
  std::optional<std::size_t> active_goto_;   // the goto entry under way
  GotoLeg goto_leg_ = GotoLeg::kAim;
};

}  // namespace driftlab
