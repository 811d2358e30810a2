// SPDX-License-Identifier: Apache-2.0
#include "tests/fuzz/fuzz_input.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace driftlab::fuzz {

namespace fs = std::filesystem;

namespace {
// Made on first use, removed when the process exits.
struct ScratchFolder {
  std::string path;
  ScratchFolder() {
    const char* tmp = std::getenv("TMPDIR");
    path = std::string(tmp && *tmp ? tmp : "/tmp") + "/driftlab-fuzz-XXXXXX";
    if (!::mkdtemp(path.data())) {
      std::perror("driftlab fuzz: mkdtemp");
      std::abort();
    }
    for (const char* linked : {"robots", "worlds"}) {
      fs::create_directory_symlink(fs::path(DRIFTLAB_SOURCE_DIR) / linked, fs::path(path) / linked);
    }
    for (const char* folder : {"scenarios", "logs", "measurements", "sweep", "compare/a", "compare/b"}) {
      fs::create_directories(fs::path(path) / folder);
    }
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};
}  // namespace

const std::string& scratch_folder() {
  static const ScratchFolder folder;
  return folder.path;
}

std::string write_input(const std::string& relative_path, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_folder() + "/" + relative_path;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) abort_on_unexpected(path, "cannot write the fuzz input");
  return path;
}

void check_config_error(const std::string& path, const std::exception& error) {
  const std::string message = error.what();
  if (message.empty()) abort_on_unexpected(path, "an empty error message");
  if (message.find('\n') != std::string::npos) abort_on_unexpected(path, ("a message of several lines: " + message).c_str());
  // It starts with the file it is about: every path given here is absolute,
  // and so is every file a loader resolves against one.
  if (message.front() != '/') abort_on_unexpected(path, ("a message naming no file first: " + message).c_str());
}

void abort_on_unexpected(const std::string& path, const char* what) {
  std::fprintf(stderr, "driftlab fuzz: %s: not a one-line ConfigError: %s\n", path.c_str(), what);
  std::abort();
}

}  // namespace driftlab::fuzz
