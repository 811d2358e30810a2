// SPDX-License-Identifier: Apache-2.0
#include "tools/command_output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include "sim/config/build_info.h"
#include "sim/config/config_error.h"
#include "sim/config/json_text.h"

namespace driftlab {

namespace {

struct State {
  OutputMode mode = OutputMode::kHuman;
  std::string command;
  std::string folder;
  JsonValue values = JsonValue::object();  // note_output_value's
  int saved_stdout = -1;  // the real stdout while fd 1 points at /dev/null
};

State& state() {
  static State s;
  return s;
}

}  // namespace

void begin_command_output(OutputMode mode, const std::string& command) {
  State& s = state();
  s.mode = mode;
  s.command = command;
  if (mode == OutputMode::kHuman) return;
  std::fflush(stdout);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) return;
  s.saved_stdout = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  ::dup2(null, STDOUT_FILENO);
  ::close(null);
}

OutputMode command_output_mode() { return state().mode; }

void note_output_folder(const std::string& folder) { state().folder = folder; }

void note_output_value(const std::string& key, const JsonValue& value) { state().values[key] = value; }

int end_command_output(int exit_code, const std::string& error) {
  State& s = state();
  // What a command printed and could not write (a full disk, a closed pipe)
  // is a result lost: never exit 0 over it.
  const auto delivered = [&](const char* what) {
    if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return exit_code;
    std::fprintf(stderr, "driftlab: cannot write %s to stdout: %s\n", what, std::strerror(errno));
    return exit_code == 0 ? 1 : exit_code;
  };
  if (s.mode == OutputMode::kHuman) return delivered("the report");
  std::fflush(stdout);
  if (s.saved_stdout >= 0) {
    ::dup2(s.saved_stdout, STDOUT_FILENO);
    ::close(s.saved_stdout);
    s.saved_stdout = -1;
  }
  if (s.mode == OutputMode::kQuiet) return exit_code;
  JsonValue summary = {{"schema_version", kJsonSchemaVersion},
                       {"driftlab_version", driftlab_version()},
                       {"driftlab_revision", driftlab_revision()},
                       {"command", s.command},
                       {"exit_code", exit_code},
                       {"error", error.empty() ? JsonValue() : JsonValue(error)},
                       {"folder", s.folder.empty() ? JsonValue() : JsonValue(s.folder)}};
  // What the folder holds, when the command got as far as writing it.
  namespace fs = std::filesystem;
  for (const char* name : {"metrics", "sweep"}) {
    const fs::path file = fs::path(s.folder) / (std::string(name) + ".json");
    std::error_code ignored;
    if (s.folder.empty() || !fs::is_regular_file(file, ignored)) continue;
    try {
      summary[name] = read_json_file(file.string());
    } catch (const ConfigError& e) {
      summary["error"] = e.what();
    }
  }
  for (const auto& [key, value] : s.values.items()) summary[key] = value;
  std::fputs(json_document(summary).c_str(), stdout);
  return delivered("the --json summary");
}

}  // namespace driftlab
