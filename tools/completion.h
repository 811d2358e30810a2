// SPDX-License-Identifier: Apache-2.0
// Shell completion made from the command line's own table (CLI11's App), so
// that a new command or option completes without a second list to keep.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace driftlab {

// A bash completion script: the subcommands, each one's options (and the
// top level's, which work after any subcommand), file names for arguments.
// Hidden subcommands (an empty group) are left out.
std::string bash_completion(const CLI::App& app);

}  // namespace driftlab
