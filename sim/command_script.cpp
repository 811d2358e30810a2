#include "sim/command_script.h"

#include <utility>

namespace driftlab {

CommandScript::CommandScript(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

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

void CommandScript::advance(double t_s, DriveController& controller) {
  while (next_ < commands_.size()) {
    const ScriptCommand& command = commands_[next_];
    double due_s = 0.0;
    if (command.trigger == ScriptCommand::Trigger::kAtTime) {
      due_s = command.at_s + command.delay_s;
    } else {
      // The previous motion (if any command was issued) must have finished.
      if (next_ > 0 && !previous_done_at_s_) {
        if (!controller.motion_done()) return;
        previous_done_at_s_ = t_s;
      }
      due_s = (previous_done_at_s_ ? *previous_done_at_s_ : 0.0) + command.delay_s;
    }
    // Times are multiples of the step; the slack keeps 2.0 from reading as 2.0000000000000004.
    if (t_s + 1e-9 < due_s) return;
    issue(command, controller);
    previous_done_at_s_.reset();
    ++next_;
  }
}

}  // namespace driftlab
