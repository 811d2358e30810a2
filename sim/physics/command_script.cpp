// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/command_script.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace driftlab {

CommandScript::CommandScript(std::vector<ScriptCommand> commands, std::optional<std::size_t> repeat_from)
    : commands_(std::move(commands)), repeat_from_(repeat_from) {
  if (repeat_from_) {
    if (*repeat_from_ >= commands_.size()) throw std::invalid_argument("CommandScript: repeat_from is past the last entry");
    for (std::size_t i = *repeat_from_; i < commands_.size(); ++i) {
      if (commands_[i].trigger != ScriptCommand::Trigger::kAfterPrevious) {
        throw std::invalid_argument("CommandScript: a repeated entry must be `after: previous`");
      }
    }
  }
}

namespace {
void issue(const ScriptCommand& command, DriveController& controller) {
  if (command.translation) {
    if (command.translation->kind == TranslationCommand::Kind::kSpeed) {
      controller.speed(command.translation->value);
    } else {
      controller.move(command.translation->value);
    }
  }
  if (command.rotation) {
    switch (command.rotation->kind) {
      case RotationCommand::Kind::kRotate: controller.rotate(command.rotation->value); break;
      case RotationCommand::Kind::kTurn: controller.turn(command.rotation->value); break;
      case RotationCommand::Kind::kTurnTo: controller.turnto(command.rotation->value); break;
    }
  }
}
}  // namespace

void CommandScript::begin_goto_leg(GotoLeg leg, DriveController& controller, const PoseSource& estimate) {
  const GotoCommand& go_to = *commands_[*active_goto_].go_to;
  const Pose2 now = estimate ? estimate(go_to.estimator) : controller.odometry();
  const double dx = go_to.X_map_goal.x_m - now.x_m, dy = go_to.X_map_goal.y_m - now.y_m;
  constexpr double kArrived_m = 0.01;  // closer than this, only the facing turn is left
  if (leg != GotoLeg::kFace && std::hypot(dx, dy) < kArrived_m) leg = GotoLeg::kFace;
  switch (leg) {
    case GotoLeg::kAim:
      controller.turn(wrap_angle(std::atan2(dy, dx) - now.theta_rad));
      break;
    case GotoLeg::kDrive:
      // Along the present heading: the distance to the goal projected on it.
      controller.move(dx * std::cos(now.theta_rad) + dy * std::sin(now.theta_rad));
      break;
    case GotoLeg::kFace:
      controller.turn(wrap_angle(go_to.X_map_goal.theta_rad - now.theta_rad));
      break;
  }
  goto_leg_ = leg;
}

std::optional<std::size_t> CommandScript::advance(double t_s, DriveController& controller,
                                                  const PoseSource& estimate) {
  std::optional<std::size_t> reached;
  if (active_goto_) {
    if (!controller.motion_done()) return reached;
    if (goto_leg_ != GotoLeg::kFace) {
      begin_goto_leg(goto_leg_ == GotoLeg::kAim ? GotoLeg::kDrive : GotoLeg::kFace, controller, estimate);
      return reached;
    }
    reached = active_goto_;
    active_goto_.reset();
    previous_done_at_s_ = t_s;  // the goto's motion finished now
  }
  bool repeated = false;  // at most once a call: a loop of commands that finish at once must not spin
  for (;;) {
    if (next_ == commands_.size()) {
      if (!repeat_from_ || repeated) break;
      next_ = *repeat_from_;
      ++repeats_;
      repeated = true;
    }
    const ScriptCommand& command = commands_[next_];
    double due_s = 0.0;
    if (command.trigger == ScriptCommand::Trigger::kAtTime) {
      due_s = command.at_s + command.delay_s;
    } else {
      // The previous motion (if any command was issued) must have finished.
      if (next_ > 0 && !previous_done_at_s_) {
        if (!controller.motion_done()) return reached;
        previous_done_at_s_ = t_s;
      }
      due_s = (previous_done_at_s_ ? *previous_done_at_s_ : 0.0) + command.delay_s;
    }
    // Times are multiples of the step; the slack keeps 2.0 from reading as 2.0000000000000004.
    if (t_s + 1e-9 < due_s) return reached;
    previous_done_at_s_.reset();
    if (command.go_to) {
      active_goto_ = next_++;
      begin_goto_leg(GotoLeg::kAim, controller, estimate);
      return reached;
    }
    issue(command, controller);
    ++next_;
  }
  return reached;
}

}  // namespace driftlab
