// SPDX-License-Identifier: Apache-2.0
// `driftlab bench`: the real-time factor of a scenario beside that of a bare
// loop stepping the same Bullet world (world, robot, time step, and the run's
// own motor setpoints) with nothing else, and the runner's overhead over it;
// then the Gaussian update and the sampling motion model, per core; the
// sonar sensor update of localization, its cone table, a sample's memory and
// office_global's real-time factor at 10,000 and 50,000 samples; scoring;
// bags against text (bag_bench.h); the figures of estimators from
// outside (external_bench.h); then the commands' fixed costs (fixed_cost_bench.h).
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace driftlab {

int run_bench(const std::string& scenario_path, int repeats);

// What every bench figure is taken with: wall seconds, and the median of repeats.
double seconds_since(std::chrono::steady_clock::time_point start);
double median(std::vector<double> values);

// This executable run with `args`, its output thrown away: its wall
// seconds; std::runtime_error when it cannot start or does not exit 0.
double driftlab_command_seconds(const std::vector<std::string>& args);

// A temporary folder for a bench's runs (/tmp/driftlab-NAME-XXXXXX),
// removed with all it holds when the bench is done or fails.
class BenchFolder {
 public:
  explicit BenchFolder(const std::string& name);
  ~BenchFolder();
  BenchFolder(const BenchFolder&) = delete;
  BenchFolder& operator=(const BenchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A file of the data driftlab ships, which the bench's rows run on
// ("scenarios/office_global.yaml"): from the install, else the source tree.
std::string shipped_file(const std::string& relative);

}  // namespace driftlab
