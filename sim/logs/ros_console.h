// SPDX-License-Identifier: Apache-2.0
// rosbag_storage and the ROS libraries under it log what they find wrong
// through console_bridge, to stderr. While one of these is alive they log
// into it instead (console_bridge's handler is process-global: one at a
// time), so a bad bag gets one line, with the library's first error in it.
#pragma once

#include <mutex>
#include <string>

#include <console_bridge/console.h>

namespace driftlab {

class CapturedRosConsole : public console_bridge::OutputHandler {
 public:
  CapturedRosConsole();
  ~CapturedRosConsole() override;
  CapturedRosConsole(const CapturedRosConsole&) = delete;
  CapturedRosConsole& operator=(const CapturedRosConsole&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char* file, int line) override;
  // " (the first error logged)", or "" when none was.
  std::string said() const;

 private:
  std::lock_guard<std::mutex> lock_;
  std::string first_error_;
};

}  // namespace driftlab
