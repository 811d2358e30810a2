// SPDX-License-Identifier: Apache-2.0
// How a command speaks on stdout: its report for people (the default),
// nothing (--quiet: errors still go to stderr, one line each), or one JSON
// document for scripts (--json), written when the command ends whatever its
// outcome:
//   {"schema_version": 1, "command": "run", "exit_code": 0, "error": null,
//    "folder": "runs/quickstart-seed1", "metrics": {...metrics.json...}}
// ("sweep" for a sweep or merge, with sweep.json's contents). The report for
// people is silenced by pointing stdout at /dev/null, so no print of any
// command can slip into the JSON.
#pragma once

#include <string>

#include "sim/config/json_text.h"

namespace driftlab {

enum class OutputMode { kHuman, kQuiet, kJson };

// Before the command runs.
void begin_command_output(OutputMode mode, const std::string& command);
OutputMode command_output_mode();
// The folder the command wrote (a run folder or a sweep folder), for --json.
void note_output_folder(const std::string& folder);
// A value the command's --json summary carries under `key` (the scores of `driftlab score`).
void note_output_value(const std::string& key, const JsonValue& value);
// After the command: for --json, the summary on the real stdout. `error` is
// the message printed on stderr, or empty. Returns the exit code to end
// with: `exit_code`, or 1 in its place when stdout could not be written.
int end_command_output(int exit_code, const std::string& error);

}  // namespace driftlab
