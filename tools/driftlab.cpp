// SPDX-License-Identifier: Apache-2.0
// The driftlab command line.
//   driftlab run SCENARIO [--seed N] [--set K=V]... [--out DIR]   run, score, write a run folder
//   driftlab run ... --record                       also write the run's log, for replay
//   driftlab run ... --bag FILE                     also write the run as a bag: .bag (ROS 1), .mcap or a folder (ROS 2)
//   driftlab run|sweep ... --allow-large            run past the cost estimate's limits (docs/reference.md, Reliability)
//   driftlab replay CONFIG [--out DIR]              estimators over a recorded log, scored against its truth
//   driftlab fit CONFIG [--window-s S] [--systematic] [--robust] [--time-offset auto|S] [--plot FILE.png]
//                                                  kR, kθ, kD (and the correction) from a log with truth
//   driftlab umbmark SCENARIO [--side L] [--runs N] | --from FILE --wheelbase B   UMBmark's square test
//   driftlab sweep SCENARIO [--seeds 1..N] [--set K=V]... [--grid K=V1,V2]... [-j N] [--shard K/N] [--check]
//                                                  many seeded runs on worker processes, statistics, a CI gate
//   driftlab merge DIR... [--out DIR]              shards of a sweep into what the whole sweep writes
//   driftlab compare A B [--check]                 each metric's change between two runs or two sweeps; B held to expect_compare
//   driftlab calibrate ...                         §1.4.6 from measurements or in the simulator
//   driftlab render SCENARIO --at T [...]          one off-screen snapshot at time T
//   driftlab plot FOLDER [--format png|svg|pdf]    a run's errors, NEES, trajectories; a sweep's metrics (matplotlib)
//   driftlab ... --quiet | --json                   nothing on stdout, or one JSON summary (tools/command_output.h)
//   driftlab bench [SCENARIO] [--repeat N]         real-time factor against a bare loop
//   driftlab bench [SCENARIO] --sweep N            a sweep's throughput on 1 and 2 workers, its overhead
//   driftlab bench --bags                          replay and fit from each bag format against text
//   driftlab score TRUTH ESTIMATE... [--align se2]  trajectories made elsewhere against the truth (evo's APE/RPE)
//   driftlab list scenarios|worlds|robots          what a name finds (SCENARIO, world:, robot: may be names)
// Exit codes: 0 all thresholds hold, 1 a threshold was missed or an estimator
// (a plugin's, a program's) failed, 2 bad input or usage.
#include <algorithm>
#include <cerrno>
#include <functional>
#include <memory>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <limits>
#include <new>
#include <stdexcept>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "estimators/calibration.h"
#include "estimators/simd_path.h"
#include "sim/config/build_info.h"
#include "sim/config/config_error.h"
#include "sim/config/install_layout.h"
#include "sim/config/nearest_name.h"
#include "sim/config/shipped_data.h"
#include "sim/external/checked_estimator.h"
#include "sim/logs/calibration_pairs.h"
#include "sim/logs/run_bag.h"
#include "sim/run/odometry_calibration.h"
#include "sim/run/run_cost.h"
#include "sim/run/run_log.h"
#include "sim/session/expectations.h"
#include "sim/logs/log_replay.h"
#include "sim/session/owned_folder.h"
#include "sim/session/run_folder.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/sweep/sweep_plan.h"
#include "tools/bag_bench.h"
#include "tools/bench.h"
#include "tools/command_output.h"
#include "tools/completion.h"
#include "tools/invocation.h"
#include "tools/man_page.h"
#include "tools/output_file.h"
#include "tools/supervised_command.h"
#include "tools/sweep_bench.h"
#include "tools/log_commands.h"
#include "tools/map_command.h"
#include "tools/run_report.h"
#include "tools/score_command.h"
#include "tools/sweep_commands.h"

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitMissed = 1;
constexpr int kExitBadInput = 2;

// `driftlab run`'s arguments.
struct RunCommandOptions {
  std::string scenario_path;
  // Read as text and checked digit by digit: "-1" is refused rather than
  // wrapped to 2^64 - 1, and 2^63 rather than clamped to 2^63 - 1.
  std::string seed_text;
  std::string out_dir;
  std::vector<std::string> sets;
  bool record = false;
  std::string bag_path;
  bool allow_large = false;
};

int run_command(const RunCommandOptions& o) {
  const std::string& scenario_path = o.scenario_path;
  const std::vector<std::string>& sets = o.sets;
  const bool record = o.record;
  const std::string& bag_path = o.bag_path;
  std::optional<std::uint64_t> seed;
  if (!o.seed_text.empty()) seed = driftlab::parse_seed(o.seed_text, "--seed");
  std::string out_dir = o.out_dir;
  std::vector<driftlab::ScenarioOverride> overrides;
  for (const std::string& set : sets) overrides.push_back(driftlab::parse_override(set, "--set"));
  const driftlab::Scenario scenario = driftlab::load_scenario(scenario_path, seed, overrides);
  // A bag is written from the whole result, as a recorded log is.
  const bool keep_everything = record || !bag_path.empty();
  std::error_code bag_error;
  if (!bag_path.empty()) driftlab::run_bag_format(bag_path);  // .bag, .mcap or a folder, before the run
  if (!bag_path.empty() && std::filesystem::exists(std::filesystem::symlink_status(bag_path, bag_error)) &&
      !driftlab::is_driftlab_bag(bag_path)) {
    std::fprintf(stderr, "driftlab run: --bag %s: exists and is not a bag driftlab wrote; give another file or remove it\n",
                 bag_path.c_str());
    return kExitBadInput;
  }
  if (const std::string excess = driftlab::run_cost_excess(driftlab::estimate_run_cost(scenario, keep_everything));
      !o.allow_large && !excess.empty()) {
    std::fprintf(stderr, "driftlab run: %s: %s; give --allow-large to run it anyway\n", scenario_path.c_str(), excess.c_str());
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = "runs/" + scenario.name + "-seed" + std::to_string(scenario.seed);
  if (!bag_path.empty() && driftlab::same_or_inside(bag_path, out_dir)) {
    // Said now, not after the run: the run folder is replaced whole, and a bag inside it is no file of its.
    std::fprintf(stderr, "driftlab run: --bag %s lies inside --out %s, which is written whole; give a path outside it\n",
                 bag_path.c_str(), out_dir.c_str());
    return kExitBadInput;
  }
  driftlab::RunOptions options;
  options.keep_encoder_readings = keep_everything;
  // The trajectories stream into the run folder as the run goes, so a run of
  // any length keeps only the last records (for the snapshots' trails). A
  // recorded run keeps everything: its log is written from the result.
  std::optional<driftlab::RunFolderWriter> folder;
  if (!keep_everything) {
    folder.emplace(out_dir);
    options.recording.folder = &*folder;
    options.recording.keep_last = driftlab::kTrailRecords;
  }
  driftlab::RunResult result;
  try {
    result = driftlab::run_scenario(scenario, options);
  } catch (const driftlab::EstimatorFailure& failure) {
    driftlab::keep_failed_run(failure, out_dir, scenario);
  }
  const auto outcomes = driftlab::check_expectations(scenario.expectations, result);
  const std::pair<std::string, std::string> invocation{"invocation.json", driftlab::invocation_json(sets)};
  if (folder) {
    folder->finish(scenario, result, outcomes, {invocation});
  } else {
    std::vector<std::pair<std::string, std::string>> files;
    if (record) files = driftlab::record_run_log(scenario, result, overrides, out_dir);
    if (!bag_path.empty()) {
      driftlab::write_run_bag(bag_path, scenario, result);
      files.emplace_back("replay_bag.yaml", driftlab::bag_replay_config(scenario, result, overrides, out_dir, bag_path));
    }
    files.push_back(invocation);
    driftlab::write_run_folder(out_dir, scenario, result, outcomes, files);
  }
  std::printf("driftlab run: %s, seed %llu: %.1f s simulated in %.2f s (%.0fx real time), hash %016llx\n",
              scenario.name.c_str(), static_cast<unsigned long long>(result.seed), result.sim_time_s,
              result.wall_time_s, result.real_time_factor(),
              static_cast<unsigned long long>(result.trajectory_hash));
  if (record) std::printf("log: %s/log/ (replay it with driftlab replay %s/replay.yaml)\n", out_dir.c_str(), out_dir.c_str());
  if (!bag_path.empty()) std::printf("bag: %s (replay it with driftlab replay %s/replay_bag.yaml)\n", bag_path.c_str(), out_dir.c_str());
  return driftlab::report_run(result, outcomes, out_dir);
}

void print_calibration(const char* what, const driftlab::CalibrationResult& r, double nominal, double to_seed_unit,
                       const char* unit, const char* seed_unit) {
  std::printf("%s, normalized to %g:", what, nominal);
  for (const double x : r.normalized) std::printf(" %.6g", x);
  std::printf("\n  mean %.6g, systematic scale (measured/encoder) %.6g [%.6g, %.6g]\n", r.mean_normalized,
              r.systematic_scale, r.systematic_scale_low, r.systematic_scale_high);
  std::printf("  sample variance (n-1) %.6g, per unit %.6g %s [%.6g, %.6g] = %.6g %s\n", r.sample_variance,
              r.variance_per_unit, unit, r.variance_per_unit_low, r.variance_per_unit_high,
              r.variance_per_unit * to_seed_unit, seed_unit);
}

// `driftlab calibrate`'s arguments: a scenario to measure in the simulator, or measured pairs.
struct CalibrateCommandOptions {
  std::string scenario_path, surface, range_pairs, turn_pairs;
  int trials = 50;
  double range_nominal = 1.0, turn_nominal = 2.0 * M_PI;
};

int calibrate_command(const CalibrateCommandOptions& o) {
  const std::string &range_pairs = o.range_pairs, &turn_pairs = o.turn_pairs;
  const double range_nominal = o.range_nominal, turn_nominal = o.turn_nominal;
  if (!o.scenario_path.empty()) {
    driftlab::SimulatedCalibrationSettings settings;
    settings.trials = o.trials;
    if (!o.surface.empty()) settings.surface = o.surface;
    const auto calibration = driftlab::calibrate_in_simulation(driftlab::load_scenario(o.scenario_path), settings);
    std::printf("%s", calibration.report().c_str());
    return kExitPassed;
  }
  if (range_pairs.empty() && turn_pairs.empty()) {
    std::fprintf(stderr, "driftlab calibrate: give --scenario, or --range-pairs and/or --turn-pairs\n");
    return kExitBadInput;
  }
  if (!range_pairs.empty()) {
    print_calibration("range", driftlab::calibrate(driftlab::read_calibration_pairs(range_pairs), range_nominal), range_nominal, 1e6,
                      "m²/m", "mm²/m");
  }
  if (!turn_pairs.empty()) {
    print_calibration("turn", driftlab::calibrate(driftlab::read_calibration_pairs(turn_pairs), turn_nominal), turn_nominal,
                      180.0 / M_PI, "rad²/rad", "deg²/deg");
  }
  return kExitPassed;
}

// `driftlab render`'s arguments.
struct RenderCommandOptions {
  std::string scenario_path, size, view = "map", out_file;
  double at_s = 0.0;
  bool allow_large = false;
};

int render_command(const RenderCommandOptions& o) {
  const std::string &scenario_path = o.scenario_path, &size = o.size, &view = o.view;
  const double at_s = o.at_s;
  std::string out_file = o.out_file;
  driftlab::Scenario scenario = driftlab::load_scenario(scenario_path);
  if (!(at_s >= 0.0 && at_s <= scenario.duration_s)) {
    std::fprintf(stderr, "driftlab render: --at must lie in [0, %g] s (the scenario's duration)\n", scenario.duration_s);
    return kExitBadInput;
  }
  if (!size.empty()) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream parse(size);
    if (!(parse >> w >> x >> h) || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192) {
      std::fprintf(stderr, "driftlab render: --size must be WxH with 16 to 8192 pixels a side, got '%s'\n", size.c_str());
      return kExitBadInput;
    }
    scenario.snapshot_options.width_px = w;
    scenario.snapshot_options.height_px = h;
  }
  if (view == "robot") {
    scenario.snapshot_options.view = driftlab::SnapshotView::kRobot;
  } else if (view != "map") {
    std::fprintf(stderr, "driftlab render: --view must be map or robot, got '%s'\n", view.c_str());
    return kExitBadInput;
  }
  scenario.duration_s = std::max(at_s, scenario.physics.step_s);
  scenario.snapshots = {{driftlab::SnapshotRequest::Kind::kEnd, 0.0}};
  if (const std::string excess = driftlab::run_cost_excess(driftlab::estimate_run_cost(scenario, false));
      !o.allow_large && !excess.empty()) {
    std::fprintf(stderr, "driftlab render: %s: %s; give --allow-large to render it anyway\n", scenario_path.c_str(), excess.c_str());
    return kExitBadInput;
  }
  driftlab::RunOptions options;
  options.recording.keep_last = driftlab::kTrailRecords;  // what `driftlab run` draws
  if (out_file.empty()) out_file = scenario.name + "-t" + std::to_string(static_cast<int>(std::lround(at_s))) + ".png";
  driftlab::check_output_file(out_file, driftlab::kPngSignature);
  const driftlab::RunResult result = driftlab::run_scenario(scenario, options);
  driftlab::write_output_file(out_file, result.snapshots.at(0).png, driftlab::kPngSignature);
  std::printf("%s: %s at t = %.2f s, %dx%d, %s view\n", out_file.c_str(), scenario.name.c_str(), result.sim_time_s,
              scenario.snapshot_options.width_px, scenario.snapshot_options.height_px, view.c_str());
  return kExitPassed;
}

// The plot script lies beside the executable (the build tree) or in the
// install's share/driftlab, so an installed or copied driftlab plots without
// its source tree.
std::string plot_script() {
  std::error_code error;
  const std::filesystem::path beside = std::filesystem::read_symlink("/proc/self/exe", error).parent_path() / "plot_run.py";
  if (!error && std::filesystem::is_regular_file(beside, error)) return beside.string();
  return driftlab::installed_file(driftlab::InstallFolder::kData, "plot_run.py");
}

// Runs the plot script with Debian's python3 (which has python3-matplotlib)
// as a child, so that --quiet and --json still have the last word; its exit
// code is the command's.
int run_plot_script(const char* command, const std::vector<std::string>& arguments) {
  const std::string script = plot_script();
  if (script.empty()) {
    std::fprintf(stderr, "driftlab %s: plot_run.py is neither beside this executable nor in ../share/driftlab; "
                         "reinstall driftlab (cmake --install)\n", command);
    return kExitBadInput;
  }
  const std::string python = std::ifstream("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> words{python, script};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t child = 0;
  if (::posix_spawnp(&child, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "driftlab %s: cannot run %s %s\n", command, python.c_str(), script.c_str());
    return kExitBadInput;
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitBadInput;
}

// An option given an empty value (`--out ""`, `--seed ""`) is a mistake
// (an unset shell variable, usually), never the same as leaving it out.
std::optional<std::string> empty_value(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() == 0 || option->get_type_size_max() == 0) continue;  // not given, or a flag
    for (const std::string& value : option->results()) {
      if (value.empty()) {
        return "driftlab " + command.get_name() + ": " + option->get_name() +
               " was given an empty value (an unset variable?): give one, or leave the option out";
      }
    }
  }
  return std::nullopt;
}

// "driftlab runn" is a mistyped subcommand, not a missing one.
std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  if (std::find(names.begin(), names.end(), argv[1]) != names.end()) return std::nullopt;
  const std::string near = driftlab::nearest_name(argv[1], names);
  std::string message = std::string("driftlab: '") + argv[1] + "' is not a driftlab command";
  if (!near.empty()) message += "; did you mean " + near + "?";
  return message + " (see driftlab --help)";
}

// One command of the table: its CLI11 subcommand, and what runs it once its
// arguments are parsed (each add_<command> keeps its options struct alive in it).
struct Command {
  CLI::App* app;
  std::function<int()> execute;
};

Command add_run(CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* run = app.add_subcommand("run", "Run a scenario, score every estimate and write a run folder");
  run->add_option("scenario", o->scenario_path, "Scenario YAML file, or a shipped scenario's name")->required();
  run->add_option("--seed", o->seed_text, "Replace the scenario's seed (0 to 2^63 - 1)");
  run->add_option("--out", o->out_dir, "Run folder to write (default runs/<scenario>-seed<N>)");
  run->add_option("--set", o->sets, "Replace a key of the scenario: estimators.mcl.count=5000 (repeatable)");
  run->add_flag("--record", o->record, "Also write the run's log (log/, replay.yaml) for driftlab replay");
  run->add_option("--bag", o->bag_path,
                  "Also write the run as a bag (tf, estimates, sonar, laser, map) and replay_bag.yaml: NAME.bag (ROS 1), "
                  "NAME.mcap (ROS 2) or a folder NAME (ROS 2, rosbag2 SQLite)");
  run->add_flag("--allow-large", o->allow_large,
                "Run even when the estimate is over a day simulated, 4 GB written or 8 GB of memory");
  return {run, [o] { return run_command(*o); }};
}

Command add_fit(CLI::App& app) {
  struct Options {
    std::string config;
    driftlab::FitCommand settings;
  };
  auto o = std::make_shared<Options>();
  CLI::App* fit = app.add_subcommand("fit", "Fit the odometry error model (kR, kθ, kD) to a log with ground truth");
  fit->add_option("config", o->config, "Replay config with odometry and truth")->required();
  fit->add_option("--window-s", o->settings.window_s, "Length of the windows the log is cut into, s")
      ->capture_default_str()->check(CLI::Range(1e-3, 1e6));
  fit->add_flag("--systematic", o->settings.systematic, "Also fit the systematic correction (distance and turn scales, drift)");
  fit->add_flag("--robust", o->settings.robust, "Leave out windows beyond 3 sigma of the fit (heavy-tailed residuals)");
  fit->add_option("--time-offset", o->settings.time_offset,
                  "The truth's clock minus the odometry's: auto (estimated from the turn rates) or seconds");
  fit->add_option("--validate", o->settings.validate,
                  "Check the model on data it was not fitted on: kfold (5 blocks in time), kfold:K, first-half or none")
      ->capture_default_str();
  fit->add_option("--out", o->settings.out_file, "Also write the YAML block to this file");
  fit->add_option("--plot", o->settings.plot_file, "Also draw the residuals against the model (QQ plot, by window length) as PNG");
  return {fit, [o] {
            return driftlab::fit_command(o->config, o->settings, [](const std::vector<std::string>& arguments) {
              return run_plot_script("fit", arguments);
            });
          }};
}

Command add_umbmark(CLI::App& app) {
  struct Options {
    std::string scenario, from;
    double side_m = 4.0, wheelbase_m = 0.0;
    int runs = 5;
  };
  auto o = std::make_shared<Options>();
  CLI::App* umbmark = app.add_subcommand("umbmark", "UMBmark's square test: Ed and Eb, the correction, the test again");
  umbmark->add_option("scenario", o->scenario, "Scenario whose robot to test in the simulator");
  umbmark->add_option("--from", o->from, "Instead: a file of logged stops, 'cw X Y' or 'ccw X Y' a line");
  umbmark->add_option("--side", o->side_m, "Side of the square, m")->capture_default_str()->check(CLI::PositiveNumber);
  umbmark->add_option("--runs", o->runs, "Runs each way")->capture_default_str()->check(CLI::Range(1, 1000));
  umbmark->add_option("--wheelbase", o->wheelbase_m, "With --from: the odometry's wheelbase, m")->check(CLI::PositiveNumber);
  return {umbmark, [o] { return driftlab::umbmark_command(o->scenario, o->from, o->side_m, o->runs, o->wheelbase_m); }};
}

Command add_replay(CLI::App& app) {
  struct Options {
    std::string config, out_dir;
    bool allow_large = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* replay = app.add_subcommand("replay", "Run a config's estimators over a recorded log, scored against its truth");
  replay->add_option("config", o->config, "Replay config YAML (docs/guide.md, Score your robot's logs)")->required();
  replay->add_option("--out", o->out_dir, "Run folder to write (default runs/<name>-replay)");
  replay->add_flag("--allow-large", o->allow_large, "Replay even when its logs would take over 8 GB of memory");
  return {replay, [o] { return driftlab::replay_command(o->config, o->out_dir, o->allow_large); }};
}

Command add_sweep(CLI::App& app) {
  auto o = std::make_shared<driftlab::SweepCommandOptions>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run a scenario over many seeds (and a grid of settings) on worker processes");
  sweep->add_option("scenario", o->scenario_file, "Scenario YAML file, or a shipped scenario's name")->required();
  sweep->add_option("--seeds", o->seeds, "Seeds: 1..200, 1,5,9 or 1..10,20..30 (default: expect_sweep.seeds, else 1..10); auto[:CAP]: batches until every bound is decided (with --check)");
  sweep->add_option("--set", o->sets, "Replace a key of the scenario in every run: key=value (repeatable)");
  sweep->add_option("--grid", o->grid, "Run every value of a key: key=v1,v2,... (repeatable: every combination)");
  sweep->add_option("-j,--jobs", o->workers, "Worker processes (default: the cores this process may use, its CPU affinity)")->check(CLI::Range(1, 1024));
  sweep->add_option("--shard", o->shard, "Run only the K-th of N deterministic slices: K/N");
  sweep->add_option("--out", o->out_dir, "Sweep folder to write (default runs/<scenario>-sweep)");
  sweep->add_option("--junit", o->junit_file, "Also write JUnit XML (runs and expect_sweep bounds) to this file");
  sweep->add_flag("--check", o->check, "Exit 1 when an expect_sweep bound of the scenario is missed");
  sweep->add_option("--baseline", o->baseline,
                    "A sweep folder (kept from main, or a release's) the new sweep is held to by the scenario's expect_compare (with --check)");
  sweep->add_flag("--bag", o->bags, "Also write each run as a bag, <out>/bags/seed<N>.bag (or .mcap), to play into an estimator");
  sweep->add_option("--bag-format", o->bag_format, "bag (ROS 1, rosbag play) or mcap (ROS 2, ros2 bag play)")
      ->capture_default_str()->check(CLI::IsMember({"bag", "mcap"}));
  sweep->add_flag("--resume", o->resume, "Continue an interrupted sweep (its <out>.partial), skipping finished runs");
  sweep->add_flag("--restart", o->restart, "Discard an interrupted sweep's finished runs (its <out>.partial) and start over");
  sweep->add_flag("--allow-large", o->allow_large,
                  "Run even when the estimate is over a day a run, 30 days in all, 4 GB written or 8 GB of memory");
  return {sweep, [o] { return driftlab::sweep_command(*o); }};
}

Command add_merge(CLI::App& app) {
  struct Options {
    std::vector<std::string> shards;
    std::string out_dir, junit_file;
    bool check = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* merge = app.add_subcommand("merge", "Combine the shard folders of a sweep into what the unsharded sweep writes");
  merge->add_option("shards", o->shards, "Sweep folders written with --shard K/N, one per K")->required();
  merge->add_option("--out", o->out_dir, "Sweep folder to write (default runs/<scenario>-sweep)");
  merge->add_option("--junit", o->junit_file, "Also write JUnit XML to this file");
  merge->add_flag("--check", o->check, "Exit 1 when an expect_sweep bound of the scenario is missed");
  return {merge, [o] { return driftlab::merge_command(o->shards, o->out_dir, o->junit_file, o->check); }};
}

Command add_compare(CLI::App& app) {
  auto o = std::make_shared<driftlab::CompareCommandOptions>();
  CLI::App* compare = app.add_subcommand("compare", "Each metric's change from A to B, with its significance for sweeps");
  compare->add_option("a", o->a, "Run folder or sweep folder (before: the baseline)")->required();
  compare->add_option("b", o->b, "Run folder or sweep folder (after: the candidate)")->required();
  compare->add_flag("--check", o->check, "Exit 1 when B is shown beyond a margin of its scenario's expect_compare (sweeps)");
  compare->add_option("--expect", o->expect_file, "The scenario whose expect_compare margins --check judges (default: B's)");
  compare->add_option("--junit", o->junit_file, "Also write JUnit XML of the margins to this file (implies --check)");
  return {compare, [o] { return driftlab::compare_command(*o); }};
}

Command add_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateCommandOptions>();
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Odometry error model by the notes' §1.4.6, from measurements or in the simulator");
  calibrate->add_option("--scenario", o->scenario_path, "Measure this scenario's robot in the simulator");
  calibrate->add_option("--trials", o->trials, "Simulated 1 m moves and full turns, each with a fresh seed")
      ->capture_default_str()->check(CLI::Range(2, 100000));
  calibrate->add_option("--surface", o->surface, "Surface of the scenario's world to calibrate on (default: its floor)");
  calibrate->add_option("--range-pairs", o->range_pairs, "File of 'encoder_m measured_m' lines");
  calibrate->add_option("--range-nominal", o->range_nominal, "Nominal move of the range pairs, m")->capture_default_str();
  calibrate->add_option("--turn-pairs", o->turn_pairs, "File of 'encoder_rad measured_rad' lines");
  calibrate->add_option("--turn-nominal", o->turn_nominal, "Nominal turn of the turn pairs, rad")->capture_default_str();
  return {calibrate, [o] { return calibrate_command(*o); }};
}

Command add_render(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* render = app.add_subcommand("render", "Render one off-screen snapshot of a scenario at a time");
  render->add_option("scenario", o->scenario_path, "Scenario YAML file, or a shipped scenario's name")->required();
  render->add_option("--at", o->at_s, "Simulated time of the snapshot, s")->required();
  render->add_option("--size", o->size, "Image size WxH (default the scenario's, 1024x1024)");
  render->add_option("--view", o->view, "map, or robot (the notes' LPS view: robot-centred, x up)")->capture_default_str();
  render->add_option("--out", o->out_file, "PNG file to write (default <scenario>-t<T>.png)");
  render->add_flag("--allow-large", o->allow_large, "Render even when the run up to --at is over a day simulated");
  return {render, [o] { return render_command(*o); }};
}

Command add_map(CLI::App& app) {
  struct Options {
    std::string world, out_yaml, format = "png";
    double resolution_m = 0.05;
  };
  auto o = std::make_shared<Options>();
  CLI::App* map = app.add_subcommand("map", "Write a world's map as a map_server map (YAML and PGM or PNG image)");
  map->add_option("world", o->world, "World file (driftlab's YAML, or a map_server map), or a shipped world's name")->required();
  map->add_option("--out", o->out_yaml, "The map's YAML file to write; its image goes beside it")->required();
  map->add_option("--resolution", o->resolution_m, "Cell size, m")->capture_default_str();
  map->add_option("--format", o->format, "png or pgm")->capture_default_str()->check(CLI::IsMember({"png", "pgm"}));
  return {map, [o] { return driftlab::map_command(o->world, o->out_yaml, o->resolution_m, o->format); }};
}

Command add_plot(CLI::App& app) {
  struct Options {
    std::string folder, format = "png";
  };
  auto o = std::make_shared<Options>();
  CLI::App* plot = app.add_subcommand(
      "plot", "Plots of a run folder (errors with ±2σ, NEES, trajectories) or of a sweep folder (each metric per combination)");
  plot->add_option("folder", o->folder, "Run folder (driftlab run, replay) or sweep folder (driftlab sweep, merge)")->required();
  plot->add_option("--format", o->format, "png, svg or pdf")->capture_default_str()->check(CLI::IsMember({"png", "svg", "pdf"}));
  return {plot, [o] { return run_plot_script("plot", {o->folder, "--format", o->format}); }};
}

Command add_bench(CLI::App& app) {
  struct Options {
    std::string scenario = "quickstart";
    int repeats = 5;
    int sweep_runs = 0;
    bool bags = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* bench = app.add_subcommand("bench", "Real-time factor of a scenario and of the bare Bullet loop");
  bench->add_option("scenario", o->scenario, "Scenario YAML file, or a shipped scenario's name")->capture_default_str();
  bench->add_option("--repeat", o->repeats, "Runs of each; the median is reported")->capture_default_str()->check(CLI::Range(1, 1000));
  bench->add_option("--sweep", o->sweep_runs, "Instead: a sweep of this many seeds on 1 and on 2 worker processes")
      ->check(CLI::Range(2, 100000));
  bench->add_flag("--bags", o->bags, "Instead: only bags against text (replay and fit of a 21-minute log from each bag format)")
      ->excludes("--sweep");
  return {bench, [o] {
            if (o->bags) {
              driftlab::print_bag_bench(o->repeats);
              return 0;
            }
            return o->sweep_runs > 0 ? driftlab::run_sweep_bench(o->scenario, o->sweep_runs, o->repeats)
                                     : driftlab::run_bench(o->scenario, o->repeats);
          }};
}

Command add_score(CLI::App& app) {
  auto o = std::make_shared<driftlab::ScoreCommandOptions>();
  CLI::App* score = app.add_subcommand(
      "score", "Score trajectories made outside driftlab (TUM, KITTI, CSV, a run folder) against the truth, as evo and as a run");
  score->add_option("truth", o->truth,
                    "The true trajectory's file or bag, a run folder (then its estimates unless files are named), "
                    "or a sweep folder written with --bag")
      ->required();
  score->add_option("estimates", o->estimates,
                    "Estimated trajectories' files or bags, each scored as its file's stem (a bag's topic's last name); "
                    "scoring a sweep folder, one folder of them, a file or bag a run");
  score->add_option("--format", o->format, "auto (by the file's ending or fields), tum, kitti or csv")
      ->capture_default_str()->check(CLI::IsMember({"auto", "tum", "kitti", "csv"}));
  score->add_option("--max-diff", o->settings.max_difference_s, "Match stamps at most this far apart, s (evo's --t_max_diff)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  score->add_option("--offset", o->settings.offset_s, "Add this to the estimates' stamps, s (evo's --t_offset)")
      ->capture_default_str()->check(CLI::Range(-1e9, 1e9));
  score->add_flag("--interpolate", o->settings.interpolate, "Interpolate the truth on SE(2) at each estimated stamp instead");
  score->add_option("--truth-max-gap", o->settings.truth_max_gap_s, "With --interpolate: across gaps in the truth up to this, s")
      ->capture_default_str()->check(CLI::Range(1e-9, 1e6));
  score->add_option("--align", o->align, "none, origin (first pose on first pose), se2 or sim2 (Umeyama; sim2 with scale)")
      ->capture_default_str()->check(CLI::IsMember({"none", "origin", "se2", "sim2"}));
  score->add_option("--delta", o->settings.rpe_delta, "RPE's pairs this far apart on the truth (evo's --delta)")
      ->capture_default_str()->check(CLI::Range(1e-9, 1e9));
  score->add_option("--delta-unit", o->delta_unit, "frames or m")->capture_default_str()->check(CLI::IsMember({"frames", "m"}));
  score->add_option("--segment-m", o->settings.rpe_segment_m, "driftlab's RPE per metre over stretches of this, m")
      ->capture_default_str()->check(CLI::Range(1e-6, 1e6));
  score->add_option("--truth-topic", o->truth_topic, "A bag's true trajectory: Odometry, PoseWithCovarianceStamped or PoseStamped")
      ->capture_default_str();
  score->add_option("--truth-tf", o->truth_tf, "Instead: the truth as a tf frame pair of the bag, PARENT:CHILD (map:base_link)");
  score->add_option("--topic", o->topics, "An estimate's topic in the bags (repeatable; default each /estimate/NAME topic)");
  score->add_option("--expect", o->expect_file,
                    "YAML of bounds, expect: {NAME: {METRIC: {max: B}}} (and a sweep's expect_sweep): exit 1 when one is missed");
  score->add_option("--estimate-offset", o->settings.offset_search_s,
                    "Estimate the estimates' time offset within +-this, s, and report it with its 95% interval")
      ->check(CLI::Range(1e-6, driftlab::kMostOffsetSearch_s));
  score->add_option("--name", o->name, "Score the one estimate of each file or bag as NAME (a sweep's files: default 'estimate')");
  score->add_flag("--localizes", o->localizes, "The estimates localize: report their convergence, allow bounds on it");
  score->add_option("--junit", o->junit_file, "Also write JUnit XML (the estimates and the bounds) to this file");
  score->add_option("--out", o->out_dir, "Scoring a sweep folder: the folder of its scores (sweep.json, sweep.csv) for compare");
  return {score, [o] { return driftlab::score_command(*o); }};
}

// What a name in a config or on the command line finds (sim/config/shipped_data.h).
Command add_list(CLI::App& app) {
  auto kind = std::make_shared<std::string>();
  CLI::App* list = app.add_subcommand("list", "The scenarios, worlds or robots driftlab and DRIFTLAB_PATH ship, by name");
  list->add_option("kind", *kind, "scenarios, worlds or robots")->required()->check(CLI::IsMember({"scenarios", "worlds", "robots"}));
  return {list, [kind] {
            const driftlab::DataKind k = *kind == "scenarios" ? driftlab::DataKind::kScenario
                                         : *kind == "worlds"  ? driftlab::DataKind::kWorld
                                                              : driftlab::DataKind::kRobot;
            const auto found = driftlab::list_data(k);
            std::size_t width = 0;
            for (const auto& [name, path] : found) width = std::max(width, name.size());
            for (const auto& [name, path] : found) std::printf("%-*s  %s\n", static_cast<int>(width), name.c_str(), path.c_str());
            if (found.empty()) {
              std::fprintf(stderr, "driftlab list: no %s found (DRIFTLAB_PATH's folders and driftlab's own)\n", kind->c_str());
              return kExitBadInput;
            }
            return kExitPassed;
          }};
}

// Hidden from --help; installed as share/bash-completion/completions/driftlab.
Command add_completion(CLI::App& app) {
  auto shell = std::make_shared<std::string>();
  CLI::App* completion = app.add_subcommand("completion", "Print a shell completion script (bash)");
  completion->add_option("shell", *shell, "bash")->required()->check(CLI::IsMember({"bash"}));
  completion->group("");
  return {completion, [&app, shell] {  // `shell` lives as long as the parser writes to it
            std::fputs(driftlab::bash_completion(app).c_str(), stdout);
            return kExitPassed;
          }};
}

// Hidden from --help; installed, gzipped, as share/man/man1/driftlab.1.gz.
Command add_manual(CLI::App& app) {
  CLI::App* manual = app.add_subcommand("manual", "Print the manual page driftlab(1), in roff");
  manual->group("");
  return {manual, [&app] {
            std::fputs(driftlab::man_page(app, driftlab::driftlab_version()).c_str(), stdout);
            return kExitPassed;
          }};
}

// The command, its errors each one line on stderr with the exit code they
// mean, and its --json summary.
int execute_command(const Command& chosen) {
  int code = kExitBadInput;
  std::string error;
  try {
    code = chosen.execute();
  } catch (const driftlab::ConfigError& e) {
    error = e.what();
    code = kExitBadInput;
  } catch (const driftlab::EstimatorFailure& e) {
    // An estimator driftlab did not build failed: the run has no result.
    error = std::string("driftlab: ") + e.what();
    code = kExitMissed;
  } catch (const std::bad_alloc&) {
    // What the bounds at load let through and this machine cannot hold.
    error = "driftlab: out of memory: the settings ask for more than this machine holds "
            "(smaller counts, sizes or durations; nothing was written as a result)";
    code = kExitBadInput;
  } catch (const std::length_error&) {
    error = "driftlab: out of memory: a setting sizes a table past what this machine can address "
            "(smaller counts, sizes or durations; nothing was written as a result)";
    code = kExitBadInput;
  } catch (const std::exception& e) {
    error = std::string("driftlab: ") + e.what();
    code = kExitBadInput;
  }
  if (!error.empty()) std::fprintf(stderr, "%s\n", error.c_str());
  return driftlab::end_command_output(code, error);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"driftlab: a headless, deterministic test bed for differential-drive pose estimators"};
  app.require_subcommand(1);
  app.set_version_flag("--version", driftlab::driftlab_version_line(), "Print driftlab's version and git revision, then exit");
  const std::vector<Command> commands = {add_run(app),     add_fit(app),     add_umbmark(app),   add_replay(app),
                                         add_sweep(app),   add_merge(app),   add_compare(app),   add_calibrate(app),
                                         add_render(app),  add_map(app),     add_plot(app),      add_bench(app),
                                         add_score(app),   add_list(app),    add_completion(app),
                                         add_manual(app)};

  // Every command: how it speaks on stdout (tools/command_output.h).
  bool quiet = false, json = false;
  app.add_flag("-q,--quiet", quiet, "Print nothing on stdout (errors still go to stderr)");
  app.add_flag("--json", json, "Print one JSON summary on stdout (exit code, folder, its metrics.json or sweep.json)");
  for (CLI::App* sub : app.get_subcommands({})) sub->fallthrough();  // after the subcommand's own arguments too

  driftlab::remember_invocation(argc, argv);
  if (const auto unknown = unknown_subcommand(app, argc, argv)) {
    std::fprintf(stderr, "%s\n", unknown->c_str());
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "driftlab: %s (see driftlab --help)\n", e.what());
    return kExitBadInput;
  }

  const auto chosen = std::find_if(commands.begin(), commands.end(), [](const Command& c) { return bool(*c.app); });
  if (chosen == commands.end()) return kExitBadInput;  // require_subcommand(1) leaves none unparsed
  if (const auto empty = empty_value(*chosen->app)) {
    std::fprintf(stderr, "%s\n", empty->c_str());
    return kExitBadInput;
  }
  if (const std::string cap = driftlab::simd_cap_error(); !cap.empty()) {
    std::fprintf(stderr, "driftlab: %s\n", cap.c_str());
    return kExitBadInput;
  }
  if (chosen->app->get_group().empty()) return chosen->execute();  // completion, manual: a script, not a command's output
  driftlab::begin_command_output(json ? driftlab::OutputMode::kJson : quiet ? driftlab::OutputMode::kQuiet
                                                                           : driftlab::OutputMode::kHuman,
                                 chosen->app->get_name());
  // Watched from a parent process: a plugin that ends driftlab, crashes or
  // hangs is named and fails the command (tools/supervised_command.h).
  return driftlab::run_supervised([&] { return execute_command(*chosen); },
                                  [](const std::string& fault) {
                                    std::fprintf(stderr, "%s\n", fault.c_str());
                                    driftlab::end_command_output(kExitMissed, fault);
                                  });
}
