// SPDX-License-Identifier: Apache-2.0
#include "tools/bag_bench.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/bench.h"

namespace driftlab {

void print_bag_bench(int repeats) {
  namespace fs = std::filesystem;
  const BenchFolder folder("bag-bench");
  const fs::path& dir = folder.path();
  const std::string scenario = shipped_file("scenarios/fit_drive.yaml");
  struct Form {
    const char* name;
    std::string config;
    std::vector<double> replay_s, fit_s;
  };
  driftlab_command_seconds({"-q", "run", scenario, "--record", "--bag", (dir / "fit.bag").string(), "--out", (dir / "ros1").string()});
  driftlab_command_seconds({"-q", "run", scenario, "--bag", (dir / "fit.mcap").string(), "--out", (dir / "mcap").string()});
  driftlab_command_seconds({"-q", "run", scenario, "--bag", (dir / "fit_sqlite").string(), "--out", (dir / "sqlite").string()});
  std::vector<Form> forms = {{"text", (dir / "ros1" / "replay.yaml").string(), {}, {}},
                             {"ROS 1 bag (LZ4)", (dir / "ros1" / "replay_bag.yaml").string(), {}, {}},
                             {"MCAP (zstd)", (dir / "mcap" / "replay_bag.yaml").string(), {}, {}},
                             {"rosbag2 SQLite", (dir / "sqlite" / "replay_bag.yaml").string(), {}, {}}};
  int replays = 0;
  for (int r = 0; r < repeats; ++r) {
    for (Form& form : forms) {  // interleaved, so a slow minute falls on every form alike
      const std::string out = (dir / ("replay" + std::to_string(++replays))).string();
      form.replay_s.push_back(driftlab_command_seconds({"-q", "replay", form.config, "--out", out}));
      form.fit_s.push_back(driftlab_command_seconds({"-q", "fit", form.config, "--window-s", "0.5", "--systematic"}));
    }
  }
  std::printf("  bags against text, fit_drive (21 min: 126,001 encoder readings, as many truth poses), `driftlab replay` and `driftlab fit`"
              " of each, interleaved, median of %d:\n",
              repeats);
  const double text_replay = median(forms[0].replay_s), text_fit = median(forms[0].fit_s);
  for (const Form& form : forms) {
    const double replay = median(form.replay_s), fit = median(form.fit_s);
    std::printf("    %-18s replay %5.2f s (%.2fx text), fit %5.2f s (%.2fx text)\n", form.name, replay, replay / text_replay, fit,
                fit / text_fit);
  }
}

}  // namespace driftlab
