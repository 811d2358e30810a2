// SPDX-License-Identifier: Apache-2.0
#include "tools/fixed_cost_bench.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/bench.h"

namespace driftlab {

void print_fixed_cost_bench(int repeats) {
  namespace fs = std::filesystem;
  const BenchFolder folder("fixed-cost-bench");
  const fs::path& dir = folder.path();
  const std::string quickstart = shipped_file("scenarios/quickstart.yaml");
  // A tenth of a second, no snapshot, no bounds (a run that short meets none).
  const std::vector<std::string> short_run = {"--set", "duration_s=0.1", "--set", "snapshots=null", "--set", "expect=null"};
  const auto with = [](std::vector<std::string> words, const std::vector<std::string>& more) {
    words.insert(words.end(), more.begin(), more.end());
    return words;
  };
  // A second of quickstart recorded, for the replay.
  driftlab_command_seconds({"-q", "run", quickstart, "--set", "duration_s=1", "--set", "snapshots=null", "--set", "expect=null",
                            "--record", "--out", (dir / "recorded").string()});
  std::vector<double> start_s, run_s, replay_s, sweep_s;
  for (int r = 0; r < repeats; ++r) {  // interleaved, so a slow minute slows all four alike
    start_s.push_back(driftlab_command_seconds({"--version"}));
    run_s.push_back(driftlab_command_seconds(with({"-q", "run", quickstart, "--out", (dir / "run").string()}, short_run)));
    replay_s.push_back(driftlab_command_seconds(
        {"-q", "replay", (dir / "recorded" / "replay.yaml").string(), "--out", (dir / "replay").string()}));
    sweep_s.push_back(driftlab_command_seconds(
        with({"-q", "sweep", quickstart, "--seeds", "1", "-j", "1", "--out", (dir / "sweep").string()}, short_run)));
  }
  std::printf("  fixed costs, each command started afresh, median of %d:\n"
              "    the process alone (driftlab --version):       %6.3f s\n"
              "    run, 0.1 s of quickstart, no snapshot:        %6.3f s\n"
              "    replay of 1 s of quickstart's log:            %6.3f s\n"
              "    sweep of one such run on one worker:          %6.3f s\n",
              repeats, median(start_s), median(run_s), median(replay_s), median(sweep_s));
}

}  // namespace driftlab
