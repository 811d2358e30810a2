// A scenario's command script: a list of timed commands to the controller's
// two channels (§1.2.3). Each entry fires either at an absolute time (`at`) or
// once the motion it follows has finished (`after: previous`), optionally
// `delay` seconds later. Entries fire strictly in order.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "sim/config_error.h"
#include "sim/drive_controller.h"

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

struct ScriptCommand {
  enum class Trigger { kAtTime, kAfterPrevious };
  Trigger trigger = Trigger::kAtTime;
  double at_s = 0.0;     // with kAtTime
  double delay_s = 0.0;  // added to the trigger's moment
  std::optional<TranslationCommand> translation;
  std::optional<RotationCommand> rotation;
  SourcePosition where;  // the entry in the scenario file
};

class CommandScript {
 public:
  explicit CommandScript(std::vector<ScriptCommand> commands);

  // Issues to `controller` every command that is due at time t. Call once per
  // control period, before DriveController::update.
  void advance(double t_s, DriveController& controller);
  bool finished() const { return next_ == commands_.size(); }
  std::size_t issued() const { return next_; }

 private:
  std::vector<ScriptCommand> commands_;
  std::size_t next_ = 0;
  std::optional<double> previous_done_at_s_;  // when the last issued motion finished
};

}  // namespace driftlab
