// SPDX-License-Identifier: Apache-2.0
// The command line's bad input, one row a class: each exits 2 with one line
// that names the flag or the file and the field, starts no work and writes
// nothing (no run or sweep folder, no partial one, nothing of the user's
// touched).
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace driftlab {
namespace {

namespace fs = std::filesystem;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

struct BadCommand {
  const char* name;
  std::string arguments;  // %D: a scratch folder (notes.txt, replay configs and logs, week.yaml), %S: scenarios/
  std::string message;    // a substring of the one line
};

std::string grid_of(int values) {
  std::string text;
  for (int i = 1; i <= values; ++i) text += (i > 1 ? "," : "") + std::to_string(i);
  return text;
}

// Long: a table, one row a class of bad command line; splitting it would only scatter it.
std::vector<BadCommand> bad_commands() {
  const std::string axis100 = grid_of(100);
  std::string eight_axes;
  for (int a = 0; a < 8; ++a) eight_axes += " --grid k" + std::to_string(a) + "=" + grid_of(256);
  return {
      // An empty value is a mistake (an unset variable), never the option left out.
      {"empty_seed", "run %S/quickstart.yaml --seed '' --out %D/r", "driftlab run: --seed was given an empty value"},
      {"empty_out", "run %S/quickstart.yaml --out ''", "driftlab run: --out was given an empty value"},
      {"empty_bag", "run %S/quickstart.yaml --bag '' --out %D/r", "driftlab run: --bag was given an empty value"},
      {"empty_junit", "sweep %S/quickstart.yaml --junit '' --out %D/sw", "driftlab sweep: --junit was given an empty value"},
      {"empty_scenario", "run '' --out %D/r", "driftlab run: scenario was given an empty value"},
      // A key swept twice, or swept and set, would label runs with values they did not run.
      {"grid_twice", "sweep %S/quickstart.yaml --grid duration_s=5,6 --grid duration_s=7 --out %D/sw",
       "--grid duration_s: this key is swept twice: give each axis once, all its values in one list"},
      {"grid_and_set", "sweep %S/quickstart.yaml --set duration_s=5 --grid duration_s=6,7 --out %D/sw",
       "--grid duration_s: this key is also given by --set duration_s=5: give it one way"},
      // Paths that could only fail once the work is done are refused before it starts.
      {"junit_in_missing_folder", "sweep %S/quickstart.yaml --seeds 1..2 --junit %D/none/j.xml --out %D/sw",
       "%D/none/j.xml: its folder %D/none does not exist (or is not a folder); make it first"},
      {"score_junit_in_missing_folder", "score %D/truth.txt %D/truth.txt --junit %D/none/j.xml",
       "%D/none/j.xml: its folder %D/none does not exist"},
      {"bag_inside_out", "run %S/quickstart.yaml --bag %D/r/run.bag --out %D/r",
       "driftlab run: --bag %D/r/run.bag lies inside --out %D/r, which is written whole; give a path outside it"},
      // Sweep sizes: checked before anything is loaded, counted without overflow.
      {"seeds_times_grid", "sweep %S/quickstart.yaml --seeds 1..1000000 --grid duration_s=" + grid_of(1000) + " --out %D/sw",
       "1000000 seeds x 1000 combinations make 1e+09 runs; at most 1000000 a sweep"},
      {"five_axes_of_100", "sweep %S/quickstart.yaml --out %D/sw --grid a=" + axis100 + " --grid b=" + axis100 + " --grid c=" +
                               axis100 + " --grid d=" + axis100 + " --grid e=" + axis100,
       "--grid: the axes (100 x 100 x 100 x 100 x 100 values) make 1e+10 combinations; at most 10000 a sweep"},
      {"eight_axes_of_256", "sweep %S/quickstart.yaml --out %D/sw" + eight_axes, "make 1.845e+19 combinations; at most 10000"},
      {"an_axis_of_1001", "sweep %S/quickstart.yaml --out %D/sw --grid duration_s=" + grid_of(1001),
       "--grid duration_s=...: holds 1001 values; at most 1000 an axis"},
      {"seeds_past_the_bound", "sweep %S/quickstart.yaml --out %D/sw --seeds 0..1000000", "more than 1000000 seeds"},
      {"shard_zero", "sweep %S/quickstart.yaml --out %D/sw --shard 0/3", "--shard 0/3: expected K/N with 1 <= K <= N <= 100000"},
      {"sweep_over_30_days", "sweep %S/quickstart.yaml --out %D/sw --seeds 1..100000",
       "would simulate 162 days in all (1e+05 runs of 140 s); the limit is 30 days; give --allow-large"},
      // Wraps and silent nonsense.
      {"seed_below_zero", "run %S/quickstart.yaml --out %D/run --seed -1", "--seed -1: must be a whole number from 0 to"},
      {"seed_past_int64", "run %S/quickstart.yaml --out %D/run --seed 9223372036854775808",
       "--seed 9223372036854775808: must be a whole number from 0 to 9223372036854775807"},
      {"list_index_of_twenty_digits", "run %S/quickstart.yaml --out %D/run --set commands.99999999999999999999.at=1",
       "commands is a list of 24 entries: '99999999999999999999' is not an index into it"},
      {"bench_repeats_past_the_bound", "bench %S/quickstart.yaml --repeat 100000", "--repeat: Value 100000 not in range 1 to 1000"},
      {"a_thousand_and_one_overrides", "run %S/quickstart.yaml --out %D/run" + [] {
         std::string sets;
         for (int i = 0; i <= 1000; ++i) sets += " --set description=" + std::to_string(i);
         return sets;
       }(),
       "quickstart.yaml, --set: 1001 overrides (--set and --grid); at most 1000"},
      // Cost before work.
      {"run_of_a_week", "run %S/quickstart.yaml --out %D/run --set duration_s=604800",
       "would simulate 7 days in 1.21e+08 physics steps (duration_s, physics.step_s); the limit is a day"},
      {"render_after_a_week", "render %D/week.yaml --at 604800 --out %D/x.png",
       "driftlab render: %D/week.yaml: would simulate 7 days"},
      {"samples_past_their_bound", "run %S/quickstart.yaml --out %D/run --set estimators.samples.count=100000000",
       "estimators.samples.count must be <= 10000000, got 100000000"},
      // A global start without free space: a small map's is checked at load, a
      // large one's (a corridor 20 km long) when the filter is built.
      {"global_start_in_a_long_corridor", "run %D/global_corridor.yaml --out %D/run",
       "%D/global_corridor.yaml:5:6: estimators.m: mcl: a global start needs free space in the map to spread the samples over"},
      // Replays: stamps and the end within the log.
      {"replay_end_past_the_log", "replay %D/gap_end.yaml --out %D/run",
       "end_s (50 s) must lie within the odometry log's stamps, 0 to 20 s"},
      {"replay_stamp_in_nanoseconds", "replay %D/ns.yaml --out %D/run", "t_s must be a time in seconds within +-1e10 s"},
      // Bags: a file that is not one, and a fit offset that is not a number.
      {"replay_a_bag_that_is_not_one", "replay %D/bag.yaml --out %D/run",
       "notes.txt: is not a ROS bag: neither a ROS 1 bag (#ROSBAG V2.0), a ROS 2 SQLite file nor an MCAP file"},
      {"run_bag_of_no_format", "run %S/quickstart.yaml --bag %D/notes.txt --out %D/run",
       "notes.txt: a bag is NAME.bag (ROS 1), NAME.mcap (ROS 2, MCAP) or a folder NAME (ROS 2, rosbag2 SQLite), not a .txt file"},
      {"fit_time_offset_not_a_number", "fit %D/gap_end.yaml --time-offset 1e400",
       "--time-offset must be auto or seconds within ±1e10, got '1e400'"},
      // Files of the user's, and folders that are not run folders.
      {"render_onto_a_users_file", "render %S/quickstart.yaml --at 1 --out %D/notes.txt",
       "notes.txt: exists and is not a file driftlab wrote; refusing to replace it"},
      {"fit_onto_a_users_file", "fit %D/gap_end.yaml --out %D/notes.txt", "notes.txt: exists and is not a file driftlab wrote"},
      {"plot_of_a_folder_without_a_run", "plot %D", "not a run folder (no trajectory.csv)"},
      {"plot_of_nothing", "plot %D/none", "driftlab plot: %D/none: not a folder"},
      // Typos: the nearest command, and the flag a value came from.
      {"mistyped_command", "runn %S/quickstart.yaml --out %D/run", "driftlab: 'runn' is not a driftlab command; did you mean run?"},
      // Names: a shipped world or scenario misspelt, where map and sweep take a name.
      {"map_of_a_misspelt_world", "map offce --out %D/map.yaml", "did you mean 'office'"},
      {"sweep_of_a_misspelt_scenario", "sweep quikstart --out %D/sw --seeds 1..2", "did you mean 'quickstart'"},
      {"grid_value_of_the_wrong_type", "sweep %S/quickstart.yaml --out %D/sw --seeds 1..2 --grid duration_s=abc,2",
       "quickstart.yaml, --grid duration_s=abc: duration_s must be a number, got 'abc'"},
  };
}

void PrintTo(const BadCommand& bad, std::ostream* out) { *out << bad.name; }

std::string substituted(std::string text, const std::string& dir) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"%D", dir}, {"%S", source_path("scenarios")}}) {
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) text.replace(at, 2, value);
  }
  return text;
}

class BadCommandTest : public ::testing::TestWithParam<BadCommand> {};

TEST_P(BadCommandTest, ExitsTwoWithOneLineAndWritesNothing) {
  const BadCommand& bad = GetParam();
  TempDir dir;
  dir.write("notes.txt", "mine\n");
  std::string ticks;
  for (int i = 0; i <= 200; ++i) ticks += std::to_string(i * 0.1) + " " + std::to_string(i * 10) + " " + std::to_string(i * 11) + "\n";
  dir.write("ticks.txt", ticks);
  dir.write("truth.txt", "0 0 0 0\n20 1 0 0\n");
  const std::string head = "robot: " + source_path("robots/pioneer3dx.urdf") + "\nestimators: {dead_reckoning: {}}\n";
  dir.write("gap_end.yaml", head + "odometry: {file: ticks.txt, format: ticks}\ntruth: {file: truth.txt}\nend_s: 50\n");
  dir.write("ns.txt", "1765900000000000000 0 0\n1765900000100000000 10 10\n");
  dir.write("ns.yaml", head + "odometry: {file: ns.txt, format: ticks}\n");
  dir.write("bag.yaml", head + "odometry: {bag: notes.txt, topic: /odom, format: velocities}\n");
  dir.write("long_corridor.yaml", "surfaces: {tile: {friction: 0.9}}\nfloor: {surface: tile}\nwalls:\n"
                                 "  - {from: [-9999, 10], to: [9999, 10]}\n  - {from: [-9999, 10.3], to: [9999, 10.3]}\n");
  dir.write("global_corridor.yaml", "name: corridor\nworld: long_corridor.yaml\nrobot: " + source_path("robots/pioneer3dx.urdf") +
                                        "\nestimators:\n  m: {type: mcl, global: true, error_model: {k_range_m2_per_m: 1e-4, "
                                        "k_turn_rad2_per_rad: 1e-4, k_drift_rad2_per_m: 1e-4}}\nsonar: {enabled: true}\n"
                                        "duration_s: 5\ncommands: [{at: 1, move: 0.5}]\n");
  dir.write("week.yaml", "name: week\nworld: " + source_path("worlds/room.yaml") + "\n" + head +
                             "duration_s: 604800\ncommands: [{at: 1, move: 0.5}]\n");
  const auto entries = [&] {
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++count;
    return count;
  };
  const std::size_t entries_before = entries();

  const auto result = run_driftlab(substituted(bad.arguments, dir.path()));
  EXPECT_EQ(result.exit_code, 2) << result.out;
  EXPECT_NE(result.out.find(substituted(bad.message, dir.path())), std::string::npos) << result.out;
  EXPECT_EQ(result.out.find('\n'), result.out.size() - 1) << "one line: " << result.out;
  EXPECT_EQ(entries(), entries_before) << "something was written";
  EXPECT_EQ(read_file(dir.path("notes.txt")), "mine\n");
}

// A report or a --json summary that cannot be written (stdout a full disk)
// is a result lost: the command fails and says so, whatever its outcome was.
TEST(CommandOutput, AStdoutThatCannotBeWrittenFailsTheCommand) {
  TempDir dir;
  const std::string path = dir.write("path.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
  const auto exit_code = [&](const std::string& flags, const std::string& out) {
    const int status = std::system((std::string(DRIFTLAB_EXE) + " " + flags + " score " + path + " " + path + " > " + out + " 2> " +
                                    dir.path("err")).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  for (const char* flags : {"", "--json"}) {
    EXPECT_EQ(exit_code(flags, "/dev/null"), 0) << flags << ": " << read_file(dir.path("err"));
    EXPECT_EQ(exit_code(flags, "/dev/full"), 1) << flags;
    EXPECT_NE(read_file(dir.path("err")).find("driftlab: cannot write "), std::string::npos) << read_file(dir.path("err"));
    EXPECT_NE(read_file(dir.path("err")).find(" to stdout: No space left on device"), std::string::npos) << read_file(dir.path("err"));
  }
  // --quiet writes nothing there: the command's own exit code.
  EXPECT_EQ(exit_code("-q", "/dev/full"), 0) << read_file(dir.path("err"));
}

INSTANTIATE_TEST_SUITE_P(Table, BadCommandTest, ::testing::ValuesIn(bad_commands()),
                         [](const ::testing::TestParamInfo<BadCommand>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace driftlab
