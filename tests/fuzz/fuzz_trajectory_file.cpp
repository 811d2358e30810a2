// SPDX-License-Identifier: Apache-2.0
// Fuzzes the readers of trajectories made elsewhere (TUM, KITTI, CSV, and
// the format told by the fields), then scores an accepted one against itself
// as `driftlab score` would: every pose matched, every error zero.
#include <cmath>

#include "sim/logs/trajectory_file.h"
#include "sim/logs/trajectory_score.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  for (const auto& as : {std::pair{"traj.tum", TrajectoryFileFormat::kTum}, std::pair{"traj.kitti", TrajectoryFileFormat::kKitti},
                         std::pair{"traj.csv", TrajectoryFileFormat::kCsv}, std::pair{"traj.txt", TrajectoryFileFormat::kAuto}}) {
    const TrajectoryFileFormat format = as.second;  // a lambda may not capture a structured binding (C++17)
    const std::string path = fuzz::write_input(std::string("logs/") + as.first, data, size);
    fuzz::expect_accept_or_config_error(path, [&] {
      const TrajectoryFile file = read_trajectory_file(path, format);
      ScoreSettings settings;
      settings.alignment = TrajectoryAlignment::kNone;
      const TrajectoryScore score = score_trajectory(file, file, settings);
      if (score.matched != file.poses.size() || !(score.ape_translation_m.max == 0.0)) {
        fuzz::abort_on_unexpected(path, "a trajectory scored against itself has an error or an unmatched pose");
      }
    });
  }
  return 0;
}
