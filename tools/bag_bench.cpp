// SPDX-License-Identifier: Apache-2.0
#include "tools/bag_bench.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/bench.h"

extern char** environ;

namespace driftlab {

namespace {

// This executable run with `args`, its output thrown away; its wall seconds.
double driftlab_seconds(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string self = "/proc/self/exe";
  argv.push_back(self.data());
  std::vector<std::string> copies = args;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("bench: cannot start driftlab");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  const double seconds = seconds_since(start);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command = "driftlab";
    for (const std::string& a : args) command += " " + a;
    throw std::runtime_error("bench: `" + command + "` failed");
  }
  return seconds;
}

}  // namespace

void print_bag_bench(int repeats) {
  namespace fs = std::filesystem;
  char folder_template[] = "/tmp/driftlab-bag-bench-XXXXXX";
  if (!::mkdtemp(folder_template)) throw std::runtime_error("bench: cannot make a temporary folder");
  const fs::path dir = folder_template;
  const std::string scenario = shipped_file("scenarios/fit_drive.yaml");
  struct Form {
    const char* name;
    std::string config;
    std::vector<double> replay_s, fit_s;
  };
  std::vector<Form> forms;
  try {
    driftlab_seconds({"-q", "run", scenario, "--record", "--bag", (dir / "fit.bag").string(), "--out", (dir / "ros1").string()});
    driftlab_seconds({"-q", "run", scenario, "--bag", (dir / "fit.mcap").string(), "--out", (dir / "mcap").string()});
    driftlab_seconds({"-q", "run", scenario, "--bag", (dir / "fit_sqlite").string(), "--out", (dir / "sqlite").string()});
    forms = {{"text", (dir / "ros1" / "replay.yaml").string(), {}, {}},
             {"ROS 1 bag (LZ4)", (dir / "ros1" / "replay_bag.yaml").string(), {}, {}},
             {"MCAP (zstd)", (dir / "mcap" / "replay_bag.yaml").string(), {}, {}},
             {"rosbag2 SQLite", (dir / "sqlite" / "replay_bag.yaml").string(), {}, {}}};
    int replays = 0;
    for (int r = 0; r < repeats; ++r) {
      for (Form& form : forms) {  // interleaved, so a slow minute falls on every form alike
        const std::string out = (dir / ("replay" + std::to_string(++replays))).string();
        form.replay_s.push_back(driftlab_seconds({"-q", "replay", form.config, "--out", out}));
        form.fit_s.push_back(driftlab_seconds({"-q", "fit", form.config, "--window-s", "0.5", "--systematic"}));
      }
    }
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  fs::remove_all(dir);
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
