// SPDX-License-Identifier: Apache-2.0
// What a run folder keeps of the command that made it (invocation.json): the
// command line word by word, the folder it ran in, and the --set overrides.
#pragma once

#include <string>
#include <vector>

namespace driftlab {

// Once, from main().
void remember_invocation(int argc, char** argv);

// {"argv": [...], "working_directory": "...", "overrides": [...]}
std::string invocation_json(const std::vector<std::string>& overrides);

}  // namespace driftlab
