// SPDX-License-Identifier: Apache-2.0
// driftlab never deletes what it did not write: run and sweep folders are
// replaced only when their marker lists everything in them; one writer at a
// time holds a folder; an interrupted sweep's finished runs are kept until
// the user says otherwise; inputs are read once, at the start.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "sim/config/json_text.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;
using driftlab::JsonValue;
using driftlab::read_json_file;

// A short scenario in the room, `duration_s` long.
std::string short_scenario(double duration_s = 2.0) {
  return "name: short\n"
         "world: " + source_path("worlds/room.yaml") + "\n"
         "robot: " + source_path("robots/pioneer3dx.urdf") + "\n"
         "duration_s: " + std::to_string(duration_s) + "\n"
         "commands:\n"
         "  - {at: 0.5, move: 0.3}\n"
         "estimators:\n"
         "  dead_reckoning: {}\n";
}

// driftlab with `arguments` in the background, its output into `log`.
pid_t start_driftlab(const std::string& arguments, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string command = "exec " + std::string(DRIFTLAB_EXE) + " " + arguments + " >" + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits (at most `limit_ms`, a minute by default) until `ready` holds.
bool eventually(const std::function<bool()>& ready, int limit_ms = 60000) {
  for (int i = 0; i < limit_ms / 10; ++i) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::size_t files_in(const std::string& folder) {
  std::error_code error;
  std::size_t n = 0;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) ++n;
  return n;
}

// Processes whose command line mentions `marker` (a test's unique folder).
std::vector<pid_t> processes_mentioning(const std::string& marker) {
  std::vector<pid_t> found;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_file(entry.path().string() + "/cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find(marker) != std::string::npos && std::stoi(name) != ::getpid()) found.push_back(std::stoi(name));
  }
  return found;
}

TEST(RunFolder, AFolderWithFilesDriftlabDidNotWriteIsNeverReplaced) {
  TempDir dir;
  const std::string scenario = dir.write("s.yaml", short_scenario());
  // A folder that looks like a run folder (metrics.json) but also holds the user's notes.
  dir.write("out/metrics.json", "{}\n");
  dir.write("out/notes.txt", "mine\n");
  const auto result = run_driftlab("run " + scenario + " --out " + dir.path("out"));
  EXPECT_EQ(result.exit_code, 2) << result.out;
  EXPECT_NE(result.out.find(dir.path("out") + ": exists and is not a run folder driftlab wrote (no .driftlab marker"),
            std::string::npos)
      << result.out;
  EXPECT_EQ(read_file(dir.path("out/notes.txt")), "mine\n");

  // A run folder driftlab wrote is replaced; once the user adds a file to it, it is not.
  ASSERT_EQ(run_driftlab("run " + scenario + " --out " + dir.path("run")).exit_code, 0);
  EXPECT_EQ(run_driftlab("run " + scenario + " --out " + dir.path("run")).exit_code, 0);
  dir.write("run/analysis/plot.png", "png");
  const auto again = run_driftlab("run " + scenario + " --out " + dir.path("run"));
  EXPECT_EQ(again.exit_code, 2) << again.out;
  EXPECT_NE(again.out.find("holds what driftlab did not write there (analysis, analysis/plot.png)"), std::string::npos)
      << again.out;
  EXPECT_EQ(read_file(dir.path("run/analysis/plot.png")), "png");
}

TEST(RunFolder, TheCurrentFolderIsNeverReplaced) {
  TempDir dir;
  const std::string scenario = dir.write("s.yaml", short_scenario());
  ASSERT_EQ(run_driftlab("run " + scenario + " --out " + dir.path("run")).exit_code, 0);
  const std::size_t before = files_in(dir.path("run"));
  for (const std::string& out : std::vector<std::string>{".", "./", "..", dir.path()}) {
    const std::string command = "cd " + dir.path("run") + " && " + std::string(DRIFTLAB_EXE) + " run " + scenario +
                                " --out " + out + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string text;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
    const int status = ::pclose(pipe);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out << ": " << text;
    EXPECT_NE(text.find("is the current folder or holds it; refusing to replace it"), std::string::npos) << text;
  }
  EXPECT_EQ(files_in(dir.path("run")), before);
}

TEST(RunFolder, KeepsTheScenarioAsReadAndTheCommandLine) {
  TempDir dir;
  const std::string text = short_scenario(600.0);
  const std::string scenario = dir.write("s.yaml", text);
  const pid_t pid = start_driftlab("run " + scenario + " --set description=changed --out " + dir.path("run"), dir.path("log"));
  // The run takes seconds; the file goes while it runs.
  ASSERT_TRUE(eventually([&] { return fs::exists(dir.path(".run.driftlab-lock")); }));
  fs::remove(scenario);
  EXPECT_EQ(wait_exit_code(pid), 0) << read_file(dir.path("log"));
  EXPECT_EQ(read_file(dir.path("run/scenario.yaml")), text);
  const JsonValue invocation = read_json_file(dir.path("run/invocation.json"));
  EXPECT_EQ(invocation.at("overrides"), JsonValue::array({"description=changed"})) << invocation;
  const std::vector<std::string> argv = invocation.at("argv");
  EXPECT_EQ(std::vector<std::string>(argv.begin() + 1, argv.end()),
            (std::vector<std::string>{"run", scenario, "--set", "description=changed", "--out", dir.path("run")}));
}

TEST(RunFolder, OneWriterAtATimeAndStaleStagingIsCleared) {
  TempDir dir;
  const std::string scenario = dir.write("s.yaml", short_scenario(600.0));
  // A staging folder of a process that has ended.
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);
  dir.write("run.partial-" + std::to_string(gone) + "/truth.tum", "half\n");
  dir.write("run.partial-" + std::to_string(gone) + "/.driftlab-staging", "# driftlab staging folder: removed if its run ends unfinished\n");
  // A folder of the user's with such a name, but no staging marker: never removed.
  const pid_t also_gone = ::fork();
  if (also_gone == 0) ::_exit(0);
  ::waitpid(also_gone, nullptr, 0);
  dir.write("run.partial-" + std::to_string(also_gone) + "/thesis.tex", "mine\n");
  const pid_t first = start_driftlab("run " + scenario + " --out " + dir.path("run"), dir.path("log"));
  ASSERT_TRUE(eventually([&] { return fs::exists(dir.path(".run.driftlab-lock")); }));
  const auto second = run_driftlab("run " + scenario + " --seed 2 --out " + dir.path("run"));
  EXPECT_EQ(second.exit_code, 2) << second.out;
  // The writer is the process `first` watches its command in (tools/supervised_command.h).
  std::smatch writer;
  ASSERT_TRUE(std::regex_search(second.out, writer, std::regex(": another driftlab \\(pid ([0-9]+)\\) is writing this run folder; refusing to share it")))
      << second.out;
  EXPECT_NE(second.out.find(dir.path("run") + ": another driftlab (pid "), std::string::npos) << second.out;
  std::ifstream stat("/proc/" + writer[1].str() + "/stat");
  std::string stat_text;
  std::getline(stat, stat_text);
  long parent = 0;
  ASSERT_EQ(std::sscanf(stat_text.c_str() + stat_text.rfind(')') + 1, " %*c %ld", &parent), 1) << stat_text;
  EXPECT_EQ(parent, first) << "pid " << writer[1] << " is not the child of the driftlab started";
  EXPECT_EQ(wait_exit_code(first), 0) << read_file(dir.path("log"));
  EXPECT_FALSE(fs::exists(dir.path("run.partial-" + std::to_string(gone))));
  EXPECT_EQ(read_file(dir.path("run.partial-" + std::to_string(also_gone) + "/thesis.tex")), "mine\n");
  EXPECT_FALSE(fs::exists(dir.path(".run.driftlab-lock")));
  EXPECT_NE(read_file(dir.path("run/metrics.json")).find("\"seed\": 1"), std::string::npos);
}

TEST(InputFile, AFifoOrADeviceIsRefusedBeforeItIsRead) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.path("fifo.yaml").c_str(), 0600), 0);
  auto result = run_driftlab("run " + dir.path("fifo.yaml"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, dir.path("fifo.yaml") + ": is not a regular file (a FIFO, a socket or a device)\n");
  result = run_driftlab("run /dev/zero");
  EXPECT_EQ(result.out, "/dev/zero: is not a regular file (a FIFO, a socket or a device)\n");
  result = run_driftlab("run " + dir.path());
  EXPECT_EQ(result.out, dir.path() + ": is a folder, not a file\n");
  // A log or a measurement file too.
  result = run_driftlab("calibrate --range-pairs " + dir.path("fifo.yaml"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, dir.path("fifo.yaml") + ": is not a regular file (a FIFO, a socket or a device)\n");
  result = run_driftlab("umbmark --from /dev/zero --wheelbase 0.3");
  EXPECT_EQ(result.out, "/dev/zero: is not a regular file (a FIFO, a socket or a device)\n");
}

// A single output file (render's PNG, fit's block, a JUnit report) replaces
// only a file of its own kind, and the refusal comes before the work.
TEST(OutputFile, AFileOfTheUsersIsNeverOverwritten) {
  TempDir dir;
  const std::string scenario = dir.write("short.yaml", short_scenario());
  const std::string notes = dir.write("notes.txt", "mine\n");
  auto result = run_driftlab("render " + scenario + " --at 1 --size 64x64 --out " + notes);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "driftlab: " + notes + ": exists and is not a file driftlab wrote; refusing to replace it\n");
  EXPECT_EQ(read_file(notes), "mine\n");
  // Its own PNG it replaces, whole (no temporary left beside it).
  const std::string png = dir.path("picture.png");
  for (int i = 0; i < 2; ++i) {
    result = run_driftlab("render " + scenario + " --at 1 --size 64x64 --out " + png);
    ASSERT_EQ(result.exit_code, 0) << result.out;
  }
  EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 3u);  // short.yaml, notes.txt, picture.png

  result = run_driftlab("sweep " + scenario + " --seeds 1..2 -j 1 --out " + dir.path("sweep") + " --junit " + notes);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "driftlab: " + notes + ": exists and is not a file driftlab wrote; refusing to replace it\n");
  EXPECT_FALSE(fs::exists(dir.path("sweep.partial")));  // refused before the sweep began
  result = run_driftlab("sweep " + scenario + " --seeds 1..2 -j 1 --out " + dir.path("sweep") + " --junit " + dir.path());
  EXPECT_EQ(result.out, "driftlab: " + dir.path() + ": exists and is not a plain file; refusing to replace it\n");
  EXPECT_EQ(read_file(notes), "mine\n");
}

// A PNG of the user's begins with the same eight bytes as driftlab's: what
// says driftlab wrote one is its text chunk "Software: driftlab" before the
// image (render, map and fit's C++; plot's matplotlib).
TEST(OutputFile, APngOfTheUsersIsAPngAndStillNotDriftlabs) {
  TempDir dir;
  const std::string scenario = dir.write("short.yaml", short_scenario());
  const std::string signature("\x89PNG\r\n\x1a\n", 8), end("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  const std::string header = std::string("\0\0\0\x0dIHDR", 8) + std::string(17, '\x01');
  const std::string text = std::string("\0\0\0\x0dtEXtSoftware\0GIMP", 21) + std::string(4, '\x02');
  const std::string late = std::string("\0\0\0\0IDAT\0\0\0\0", 12) + std::string("\0\0\0\x11tEXtSoftware\0driftlab", 25) +
                           std::string(4, '\x03');  // after the image: not where driftlab's is
  const std::vector<std::string> users = {signature + end, signature + header + end, signature + header + text + end,
                                          signature + header + late + end};
  for (std::size_t i = 0; i < users.size(); ++i) {
    const std::string png = dir.write("mine" + std::to_string(i) + ".png", users[i]);
    const auto result = run_driftlab("render " + scenario + " --at 1 --size 64x64 --out " + png);
    EXPECT_EQ(result.exit_code, 2) << i;
    EXPECT_EQ(result.out, "driftlab: " + png + ": exists and is not a file driftlab wrote; refusing to replace it\n");
    EXPECT_EQ(read_file(png), users[i]);
  }
  const std::string map_png = dir.write("m.png", users[1]);
  const auto map = run_driftlab("map " + source_path("worlds/room.yaml") + " --out " + dir.path("m.yaml"));
  EXPECT_EQ(map.exit_code, 2) << map.out;
  EXPECT_NE(map.out.find(map_png + ": exists and is not a file driftlab wrote"), std::string::npos) << map.out;
  EXPECT_EQ(read_file(map_png), users[1]);

  // plot writes errors.png and its siblings into a run folder: a user's file
  // of that name there stays; once gone, plot writes its own, and replaces them.
  ASSERT_EQ(run_driftlab("run " + scenario + " --out " + dir.path("run")).exit_code, 0);
  dir.write("run/errors.png", users[2]);
  const auto refused = run_driftlab("plot " + dir.path("run"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "driftlab plot: " + dir.path("run/errors.png") + ": exists and is not a file driftlab wrote; refusing to replace it\n");
  EXPECT_EQ(read_file(dir.path("run/errors.png")), users[2]);
  fs::remove(dir.path("run/errors.png"));
  for (int i = 0; i < 2; ++i) ASSERT_EQ(run_driftlab("plot " + dir.path("run")).exit_code, 0);
  EXPECT_NE(read_file(dir.path("run/errors.png")).find(std::string("tEXtSoftware\0driftlab", 21)), std::string::npos);
}

TEST(SweepFolder, AnInterruptedSweepsRunsAreKeptUntilTheUserSaysOtherwise) {
  TempDir dir;
  const std::string scenario = dir.write("s.yaml", short_scenario(60.0));
  const std::string out = dir.path("sweep");
  const std::string args = "sweep " + scenario + " --seeds 1..400 -j 2 --out " + out;
  const pid_t pid = start_driftlab(args, dir.path("log"));
  ASSERT_TRUE(eventually([&] { return files_in(out + ".partial/records") >= 4; }));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit_code(pid), 128 + SIGINT);
  const std::string log = read_file(dir.path("log"));
  EXPECT_NE(log.find("driftlab sweep: interrupted; the finished runs are kept, continue with:\n  driftlab sweep " +
                     scenario + " --seeds 1..400 --out " + out + " --resume\n"),
            std::string::npos)
      << log;
  const std::size_t kept = files_in(out + ".partial/records");
  ASSERT_GE(kept, 4u);
  // Without --resume nothing is thrown away.
  const auto fresh = run_driftlab(args);
  EXPECT_EQ(fresh.exit_code, 2) << fresh.out;
  EXPECT_NE(fresh.out.find(out + ".partial: an interrupted sweep left "), std::string::npos) << fresh.out;
  EXPECT_NE(fresh.out.find(" finished runs here; continue it with --resume, or discard them with --restart"),
            std::string::npos);
  EXPECT_GE(files_in(out + ".partial/records"), kept);
  // Another plan is not this sweep's continuation.
  const auto other = run_driftlab("sweep " + scenario + " --seeds 1..5 --out " + out + " --resume");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.out.find("the interrupted sweep had another plan"), std::string::npos) << other.out;
  const auto restart = run_driftlab("sweep " + scenario + " --seeds 1..3 --out " + out + " --restart");
  EXPECT_EQ(restart.exit_code, 0) << restart.out;
  EXPECT_NE(read_file(out + "/sweep.csv").find("\n2,0,3,ok,"), std::string::npos);
}

TEST(SweepFolder, ItsWorkersDieWithTheirParent) {
  TempDir dir;
  // Runs of several seconds each: a worker that outlived its parent would finish its run first.
  const std::string scenario = dir.write("s.yaml", short_scenario(3000.0));
  const std::string out = dir.path("orphans");
  const pid_t pid = start_driftlab("sweep " + scenario + " --seeds 1..20 -j 2 --out " + out, dir.path("log"));
  ASSERT_TRUE(eventually([&] { return processes_mentioning(out).size() >= 3; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // both workers are well into their runs
  ::kill(pid, SIGKILL);
  wait_exit_code(pid);
  EXPECT_TRUE(eventually([&] { return processes_mentioning(out).empty(); }, 1000)) << processes_mentioning(out).size();
}

TEST(SweepFolder, TwoSweepsDoNotShareAFolderAndMergeDoesNotOverwriteItsShards) {
  TempDir dir;
  const std::string scenario = dir.write("s.yaml", short_scenario(600.0));
  const std::string out = dir.path("sweep");
  const pid_t first = start_driftlab("sweep " + scenario + " --seeds 1..2 -j 2 --out " + out, dir.path("log"));
  ASSERT_TRUE(eventually([&] { return fs::exists(dir.path(".sweep.driftlab-lock")); }));
  const auto second = run_driftlab("sweep " + scenario + " --seeds 3..4 --out " + out);
  EXPECT_EQ(second.exit_code, 2) << second.out;
  EXPECT_NE(second.out.find("is writing this sweep folder; refusing to share it"), std::string::npos) << second.out;
  EXPECT_EQ(wait_exit_code(first), 0) << read_file(dir.path("log"));

  const std::string short_one = dir.write("t.yaml", short_scenario());
  ASSERT_EQ(run_driftlab("sweep " + short_one + " --seeds 1..4 --shard 1/2 --out " + dir.path("a")).exit_code, 0);
  ASSERT_EQ(run_driftlab("sweep " + short_one + " --seeds 1..4 --shard 2/2 --out " + dir.path("b")).exit_code, 0);
  const std::string a_before = read_file(dir.path("a/sweep.json"));
  const auto merge = run_driftlab("merge " + dir.path("a") + " " + dir.path("b") + " --out " + dir.path("a"));
  EXPECT_EQ(merge.exit_code, 2) << merge.out;
  EXPECT_NE(merge.out.find("would replace the shard " + dir.path("a") + " it merges"), std::string::npos) << merge.out;
  EXPECT_EQ(read_file(dir.path("a/sweep.json")), a_before);
  // A sweep folder the user added to is not replaced either.
  dir.write("b/notes.txt", "mine\n");
  const auto over = run_driftlab("sweep " + short_one + " --seeds 1..4 --shard 2/2 --out " + dir.path("b"));
  EXPECT_EQ(over.exit_code, 2) << over.out;
  EXPECT_NE(over.out.find("holds what driftlab did not write there (notes.txt)"), std::string::npos) << over.out;
}

}  // namespace
