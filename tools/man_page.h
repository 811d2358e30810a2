// SPDX-License-Identifier: Apache-2.0
// The manual page, driftlab(1), made from the command line's own table
// (CLI11's App) like the bash completion, so that it never lists a command
// or an option the program does not have.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace driftlab {

// A man(7) page: each visible subcommand with its arguments and options, the
// options every command takes, the exit codes, DRIFTLAB_PATH and the files.
std::string man_page(const CLI::App& app, const std::string& version);

}  // namespace driftlab
