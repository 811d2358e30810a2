// SPDX-License-Identifier: Apache-2.0
// Shared helpers for the sim tests: paths into the source tree and temporary
// files for inline scenarios, worlds and robots.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "estimators/map2d.h"
#include "sim/config/config_error.h"

namespace driftlab::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(DRIFTLAB_SOURCE_DIR) + "/" + relative;
}

// A fresh directory per test, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("driftlab_test_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }
  std::string path(const std::string& name = "") const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Pearson's χ² of counts against expected counts, pooling each bin whose
// expected count is under 5 into the next (the last bin closes the pool).
struct ChiSquare {
  double statistic = 0.0;
  int degrees_of_freedom = 0;
};

inline ChiSquare pearson_chi_square(const std::vector<double>& counts, const std::vector<double>& expected) {
  ChiSquare result;
  double pooled_count = 0.0, pooled_expected = 0.0;
  int cells = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    pooled_count += counts[b];
    pooled_expected += expected[b];
    if (pooled_expected < 5.0 && b + 1 < counts.size()) continue;
    result.statistic += (pooled_count - pooled_expected) * (pooled_count - pooled_expected) / pooled_expected;
    pooled_count = pooled_expected = 0.0;
    ++cells;
  }
  result.degrees_of_freedom = cells - 1;
  return result;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

// Runs the driftlab command line (the build's) with these arguments.
inline CommandResult run_driftlab(const std::string& arguments) {
  CommandResult result;
  const std::string command = std::string(DRIFTLAB_EXE) + " " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) result.out += buffer;
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// The message of the ConfigError that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A 4 m × 4 m room inside 0.1 m walls: inner faces at x, y = ±2.
inline Map2D square_room() {
  Map2D map;
  map.add_rectangle({{0.0, 2.05}, {2.1, 0.05}, 0.0});
  map.add_rectangle({{0.0, -2.05}, {2.1, 0.05}, 0.0});
  map.add_rectangle({{2.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  map.add_rectangle({{-2.05, 0.0}, {2.1, 0.05}, M_PI / 2.0});
  return map;
}

}  // namespace driftlab::testing
