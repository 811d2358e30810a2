// SPDX-License-Identifier: Apache-2.0
// What every fuzz target shares: the input written to a file (the loaders
// read paths, as driftlab does), and the contract under test: a loader either
// accepts its input or throws one ConfigError, a single line naming the file.
// Anything else escaping it (another exception, a multi-line message) aborts,
// so libFuzzer keeps the input as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "sim/config/config_error.h"

namespace driftlab::fuzz {

// A scratch folder of this process, made once, with robots/ and worlds/
// linked to the repository's so that a scenario's `../robots/...` resolves.
const std::string& scratch_folder();

// Writes the input to scratch_folder()/relative_path and returns that path.
std::string write_input(const std::string& relative_path, const std::uint8_t* data, std::size_t size);

void check_config_error(const std::string& path, const std::exception& error);  // aborts unless well-formed
[[noreturn]] void abort_on_unexpected(const std::string& path, const char* what);

// Runs `load`; returns normally when it succeeds or throws a well-formed
// ConfigError naming `path`, aborts with a message otherwise.
template <typename Load>
void expect_accept_or_config_error(const std::string& path, Load&& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    check_config_error(path, e);
  } catch (const std::exception& e) {
    abort_on_unexpected(path, e.what());
  } catch (...) {
    abort_on_unexpected(path, "an exception not derived from std::exception");
  }
}

}  // namespace driftlab::fuzz
