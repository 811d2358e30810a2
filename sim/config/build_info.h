// SPDX-License-Identifier: Apache-2.0
// What a result was computed with: driftlab's version (CMake's project
// version) and the git revision of the build. `driftlab --version` prints
// both; metrics.json, sweep.json and the JUnit file carry them, so a number
// can be traced to the code that produced it.
#pragma once

#include <string>

namespace driftlab {

// "0.2.0".
const char* driftlab_version();
// "5e0d237abc12", "5e0d237abc12-dirty" (tracked files changed), or "unknown"
// (built outside a git checkout).
const char* driftlab_revision();
// "driftlab 0.2.0 (revision 5e0d237abc12)".
std::string driftlab_version_line();

}  // namespace driftlab
