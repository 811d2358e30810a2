// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/ros_console.h"

namespace driftlab {

namespace {
std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

CapturedRosConsole::CapturedRosConsole() : lock_(console_mutex()) { console_bridge::useOutputHandler(this); }

CapturedRosConsole::~CapturedRosConsole() { console_bridge::restorePreviousOutputHandler(); }

void CapturedRosConsole::log(const std::string& text, console_bridge::LogLevel level, const char*, int) {
  if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
}

std::string CapturedRosConsole::said() const { return first_error_.empty() ? "" : " (" + first_error_ + ")"; }

}  // namespace driftlab
