// SPDX-License-Identifier: Apache-2.0
// The driftlab command line.
//   driftlab run SCENARIO [--seed N] [--set K=V]... [--out DIR]   run, score, write a run folder
//   driftlab run ... --record                       also write the run's log, for replay
//   driftlab run ... --bag FILE                     also write the run as a ROS 1 bag (and replay_bag.yaml)
//   driftlab run|sweep ... --allow-large            run past the cost estimate's limits (docs/reference.md, Reliability)
//   driftlab replay CONFIG [--out DIR]              estimators over a recorded log, scored against its truth
//   driftlab fit CONFIG [--window-s S] [--systematic] [--robust] [--time-offset auto|S] [--plot FILE.png]
//                                                  kR, kθ, kD (and the correction) from a log with truth
//   driftlab umbmark SCENARIO [--side L] [--runs N] | --from FILE --wheelbase B   UMBmark's square test
//   driftlab sweep SCENARIO [--seeds 1..N] [--set K=V]... [--grid K=V1,V2]... [-j N] [--shard K/N] [--check]
//                                                  many seeded runs on worker processes, statistics, a CI gate
//   driftlab merge DIR... [--out DIR]              shards of a sweep into what the whole sweep writes
//   driftlab compare A B                           each metric's change between two runs or two sweeps
//   driftlab calibrate ...                         §1.4.6 from measurements or in the simulator
//   driftlab render SCENARIO --at T [...]          one off-screen snapshot at time T
//   driftlab plot FOLDER [--format png|svg|pdf]    a run's errors, NEES, trajectories; a sweep's metrics (matplotlib)
//   driftlab ... --quiet | --json                   nothing on stdout, or one JSON summary (tools/command_output.h)
//   driftlab bench [SCENARIO] [--repeat N]         real-time factor against a bare loop
//   driftlab bench [SCENARIO] --sweep N            a sweep's throughput on 1 and 2 workers, its overhead
// Exit codes: 0 all thresholds hold, 1 a threshold was missed or an estimator
// (a plugin's, a program's) failed, 2 bad input or usage.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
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
#include "sim/config/build_info.h"
#include "sim/config/config_error.h"
#include "sim/config/nearest_name.h"
#include "sim/external/checked_estimator.h"
#include "sim/logs/calibration_pairs.h"
#include "sim/logs/ros1_bag_writer.h"
#include "sim/run/odometry_calibration.h"
#include "sim/run/run_cost.h"
#include "sim/run/run_log.h"
#include "sim/session/expectations.h"
#include "sim/logs/log_replay.h"
#include "sim/session/run_folder.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/sweep/sweep_plan.h"
#include "tools/bench.h"
#include "tools/command_output.h"
#include "tools/invocation.h"
#include "tools/output_file.h"
#include "tools/sweep_bench.h"
#include "tools/log_commands.h"
#include "tools/map_command.h"
#include "tools/run_report.h"
#include "tools/sweep_commands.h"

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitMissed = 1;
constexpr int kExitBadInput = 2;

int run_command(const std::string& scenario_path, std::optional<std::uint64_t> seed,
                const std::vector<std::string>& sets, std::string out_dir, bool record, const std::string& bag_path,
                bool allow_large) {
  std::vector<driftlab::ScenarioOverride> overrides;
  for (const std::string& set : sets) overrides.push_back(driftlab::parse_override(set, "--set"));
  const driftlab::Scenario scenario = driftlab::load_scenario(scenario_path, seed, overrides);
  // A bag is written from the whole result, as a recorded log is.
  const bool keep_everything = record || !bag_path.empty();
  std::error_code bag_error;
  if (!bag_path.empty() && std::filesystem::exists(std::filesystem::symlink_status(bag_path, bag_error)) &&
      !driftlab::is_driftlab_bag(bag_path)) {
    std::fprintf(stderr, "driftlab run: --bag %s: exists and is not a bag driftlab wrote; give another file or remove it\n",
                 bag_path.c_str());
    return kExitBadInput;
  }
  if (const std::string excess = driftlab::run_cost_excess(driftlab::estimate_run_cost(scenario, keep_everything));
      !allow_large && !excess.empty()) {
    std::fprintf(stderr, "driftlab run: %s: %s; give --allow-large to run it anyway\n", scenario_path.c_str(), excess.c_str());
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = "runs/" + scenario.name + "-seed" + std::to_string(scenario.seed);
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
  const driftlab::RunResult result = driftlab::run_scenario(scenario, options);
  const auto outcomes = driftlab::check_expectations(scenario.expectations, result);
  const std::pair<std::string, std::string> invocation{"invocation.json", driftlab::invocation_json(sets)};
  if (folder) {
    folder->finish(scenario, result, outcomes, {invocation});
  } else {
    std::vector<std::pair<std::string, std::string>> files;
    if (record) files = driftlab::record_run_log(scenario, result, overrides, out_dir);
    if (!bag_path.empty()) {
      driftlab::write_run_bag(bag_path, scenario, result);
      // A replay does not read laser scans from a bag yet: a run with the
      // laser gets its bag (/scan for rviz and Foxglove) but no replay_bag.yaml.
      if (!scenario.laser.enabled) {
        files.emplace_back("replay_bag.yaml", driftlab::bag_replay_config(scenario, result, overrides, out_dir, bag_path));
      }
    }
    files.push_back(invocation);
    driftlab::write_run_folder(out_dir, scenario, result, outcomes, files);
  }
  std::printf("driftlab run: %s, seed %llu: %.1f s simulated in %.2f s (%.0fx real time), hash %016llx\n",
              scenario.name.c_str(), static_cast<unsigned long long>(result.seed), result.sim_time_s,
              result.wall_time_s, result.real_time_factor(),
              static_cast<unsigned long long>(result.trajectory_hash));
  if (record) std::printf("log: %s/log/ (replay it with driftlab replay %s/replay.yaml)\n", out_dir.c_str(), out_dir.c_str());
  if (!bag_path.empty() && !scenario.laser.enabled) {
    std::printf("bag: %s (replay it with driftlab replay %s/replay_bag.yaml)\n", bag_path.c_str(), out_dir.c_str());
  } else if (!bag_path.empty()) {
    std::printf("bag: %s (its laser scans on /scan; a replay reads scans from --record's log/laser.txt, not from a bag)\n",
                bag_path.c_str());
  }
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

int calibrate_command(const std::string& scenario_path, int trials, const std::string& surface,
                      const std::string& range_pairs, double range_nominal, const std::string& turn_pairs,
                      double turn_nominal) {
  if (!scenario_path.empty()) {
    driftlab::SimulatedCalibrationSettings settings;
    settings.trials = trials;
    if (!surface.empty()) settings.surface = surface;
    const auto calibration = driftlab::calibrate_in_simulation(driftlab::load_scenario(scenario_path), settings);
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

int render_command(const std::string& scenario_path, double at_s, const std::string& size, const std::string& view,
                   std::string out_file, bool allow_large) {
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
      !allow_large && !excess.empty()) {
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

// The plot script lies beside the executable (the build tree) or in
// ../share/driftlab (an installed one); found from the executable's own path,
// so an installed or copied driftlab plots without its source tree.
std::string plot_script() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "";
  for (const std::filesystem::path& candidate :
       {exe.parent_path() / "plot_run.py", exe.parent_path().parent_path() / "share" / "driftlab" / "plot_run.py"}) {
    if (std::filesystem::is_regular_file(candidate, error)) return candidate.string();
  }
  return "";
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

int plot_command(const std::string& folder, const std::string& format) {
  return run_plot_script("plot", {folder, "--format", format});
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

// A bash completion script made from the command table: the subcommands,
// each one's options, file names for its arguments.
std::string bash_completion(const CLI::App& app) {
  std::string top;  // --quiet, --json: after any subcommand too
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) top += " --" + name;
  }
  std::string names, cases;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_group().empty()) continue;  // hidden
    names += (names.empty() ? "" : " ") + sub->get_name();
    std::string options;
    for (const CLI::Option* option : sub->get_options()) {
      for (const std::string& name : option->get_lnames()) options += " --" + name;
      for (const std::string& name : option->get_snames()) options += " -" + name;
    }
    cases += "    " + sub->get_name() + ") options=\"" + (options + top).substr(1) + "\" ;;\n";
  }
  return "# bash completion for driftlab, generated by `driftlab completion bash` from its command table.\n"
         "_driftlab() {\n"
         "  local cur=${COMP_WORDS[COMP_CWORD]} command=\"\" options i\n"
         "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
         "    case ${COMP_WORDS[i]} in\n"
         "      " + std::regex_replace(names, std::regex(" "), "|") + ") command=${COMP_WORDS[i]}; break ;;\n"
         "    esac\n"
         "  done\n"
         "  case $command in\n" + cases +
         "    *) options=\"" + names + top + "\" ;;\n"
         "  esac\n"
         "  if [[ $cur == -* || -z $command ]]; then\n"
         "    mapfile -t COMPREPLY < <(compgen -W \"$options\" -- \"$cur\")\n"
         "  else\n"
         "    mapfile -t COMPREPLY < <(compgen -f -- \"$cur\")\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -o bashdefault -F _driftlab driftlab\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"driftlab: a headless, deterministic test bed for differential-drive pose estimators"};
  app.require_subcommand(1);
  app.set_version_flag("--version", driftlab::driftlab_version_line(), "Print driftlab's version and git revision, then exit");

  std::string scenario_path;
  // Read as text and checked digit by digit: "-1" is refused rather than
  // wrapped to 2^64 - 1, and 2^63 rather than clamped to 2^63 - 1.
  std::string seed_text;
  std::string out_dir;
  CLI::App* run = app.add_subcommand("run", "Run a scenario, score every estimate and write a run folder");
  run->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  run->add_option("--seed", seed_text, "Replace the scenario's seed (0 to 2^63 - 1)");
  run->add_option("--out", out_dir, "Run folder to write (default runs/<scenario>-seed<N>)");
  std::vector<std::string> run_sets;
  run->add_option("--set", run_sets, "Replace a key of the scenario: estimators.mcl.count=5000 (repeatable)");
  bool run_record = false;
  run->add_flag("--record", run_record, "Also write the run's log (log/, replay.yaml) for driftlab replay");
  std::string run_bag;
  run->add_option("--bag", run_bag, "Also write the run as a ROS 1 bag (tf, estimates, sonar, laser, map) and replay_bag.yaml");
  bool run_allow_large = false;
  run->add_flag("--allow-large", run_allow_large,
                "Run even when the estimate is over a day simulated, 4 GB written or 8 GB of memory");

  std::string fit_config;
  driftlab::FitCommand fit_settings;
  CLI::App* fit = app.add_subcommand("fit", "Fit the odometry error model (kR, kθ, kD) to a log with ground truth");
  fit->add_option("config", fit_config, "Replay config with odometry and truth")->required();
  fit->add_option("--window-s", fit_settings.window_s, "Length of the windows the log is cut into, s")
      ->capture_default_str()->check(CLI::Range(1e-3, 1e6));
  fit->add_flag("--systematic", fit_settings.systematic, "Also fit the systematic correction (distance and turn scales, drift)");
  fit->add_flag("--robust", fit_settings.robust, "Leave out windows beyond 3 sigma of the fit (heavy-tailed residuals)");
  fit->add_option("--time-offset", fit_settings.time_offset,
                  "The truth's clock minus the odometry's: auto (estimated from the turn rates) or seconds");
  fit->add_option("--out", fit_settings.out_file, "Also write the YAML block to this file");
  fit->add_option("--plot", fit_settings.plot_file, "Also draw the residuals against the model (QQ plot, by window length) as PNG");

  std::string umbmark_scenario, umbmark_from;
  double umbmark_side = 4.0, umbmark_wheelbase = 0.0;
  int umbmark_runs = 5;
  CLI::App* umbmark = app.add_subcommand("umbmark", "UMBmark's square test: Ed and Eb, the correction, the test again");
  umbmark->add_option("scenario", umbmark_scenario, "Scenario whose robot to test in the simulator");
  umbmark->add_option("--from", umbmark_from, "Instead: a file of logged stops, 'cw X Y' or 'ccw X Y' a line");
  umbmark->add_option("--side", umbmark_side, "Side of the square, m")->capture_default_str()->check(CLI::PositiveNumber);
  umbmark->add_option("--runs", umbmark_runs, "Runs each way")->capture_default_str()->check(CLI::Range(1, 1000));
  umbmark->add_option("--wheelbase", umbmark_wheelbase, "With --from: the odometry's wheelbase, m")->check(CLI::PositiveNumber);

  std::string replay_config, replay_out;
  CLI::App* replay = app.add_subcommand("replay", "Run a config's estimators over a recorded log, scored against its truth");
  replay->add_option("config", replay_config, "Replay config YAML (docs/guide.md, Score your robot's logs)")->required();
  replay->add_option("--out", replay_out, "Run folder to write (default runs/<name>-replay)");
  bool replay_allow_large = false;
  replay->add_flag("--allow-large", replay_allow_large, "Replay even when its logs would take over 8 GB of memory");

  driftlab::SweepCommandOptions sweep_options;
  CLI::App* sweep = app.add_subcommand("sweep", "Run a scenario over many seeds (and a grid of settings) on worker processes");
  sweep->add_option("scenario", sweep_options.scenario_file, "Scenario YAML file")->required();
  sweep->add_option("--seeds", sweep_options.seeds, "Seeds: 1..200, 1,5,9 or 1..10,20..30 (default: expect_sweep.seeds, else 1..10)");
  sweep->add_option("--set", sweep_options.sets, "Replace a key of the scenario in every run: key=value (repeatable)");
  sweep->add_option("--grid", sweep_options.grid, "Run every value of a key: key=v1,v2,... (repeatable: every combination)");
  sweep->add_option("-j,--jobs", sweep_options.workers, "Worker processes (default: the cores this process may use, its CPU affinity)")->check(CLI::Range(1, 1024));
  sweep->add_option("--shard", sweep_options.shard, "Run only the K-th of N deterministic slices: K/N");
  sweep->add_option("--out", sweep_options.out_dir, "Sweep folder to write (default runs/<scenario>-sweep)");
  sweep->add_option("--junit", sweep_options.junit_file, "Also write JUnit XML (runs and expect_sweep bounds) to this file");
  sweep->add_flag("--check", sweep_options.check, "Exit 1 when an expect_sweep bound of the scenario is missed");
  sweep->add_flag("--resume", sweep_options.resume, "Continue an interrupted sweep (its <out>.partial), skipping finished runs");
  sweep->add_flag("--restart", sweep_options.restart, "Discard an interrupted sweep's finished runs (its <out>.partial) and start over");
  sweep->add_flag("--allow-large", sweep_options.allow_large,
                  "Run even when the estimate is over a day a run, 30 days in all, 4 GB written or 8 GB of memory");

  std::vector<std::string> merge_dirs;
  std::string merge_out, merge_junit;
  bool merge_check = false;
  CLI::App* merge = app.add_subcommand("merge", "Combine the shard folders of a sweep into what the unsharded sweep writes");
  merge->add_option("shards", merge_dirs, "Sweep folders written with --shard K/N, one per K")->required();
  merge->add_option("--out", merge_out, "Sweep folder to write (default runs/<scenario>-sweep)");
  merge->add_option("--junit", merge_junit, "Also write JUnit XML to this file");
  merge->add_flag("--check", merge_check, "Exit 1 when an expect_sweep bound of the scenario is missed");

  std::string compare_a, compare_b;
  CLI::App* compare = app.add_subcommand("compare", "Each metric's change from A to B, with its significance for sweeps");
  compare->add_option("a", compare_a, "Run folder or sweep folder (before)")->required();
  compare->add_option("b", compare_b, "Run folder or sweep folder (after)")->required();

  std::string calibrate_scenario, surface, range_pairs, turn_pairs;
  int trials = 50;
  double range_nominal = 1.0, turn_nominal = 2.0 * M_PI;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Odometry error model by the notes' §1.4.6, from measurements or in the simulator");
  calibrate->add_option("--scenario", calibrate_scenario, "Measure this scenario's robot in the simulator");
  calibrate->add_option("--trials", trials, "Simulated 1 m moves and full turns, each with a fresh seed")
      ->capture_default_str()->check(CLI::Range(2, 100000));
  calibrate->add_option("--surface", surface, "Surface of the scenario's world to calibrate on (default: its floor)");
  calibrate->add_option("--range-pairs", range_pairs, "File of 'encoder_m measured_m' lines");
  calibrate->add_option("--range-nominal", range_nominal, "Nominal move of the range pairs, m")->capture_default_str();
  calibrate->add_option("--turn-pairs", turn_pairs, "File of 'encoder_rad measured_rad' lines");
  calibrate->add_option("--turn-nominal", turn_nominal, "Nominal turn of the turn pairs, rad")->capture_default_str();

  std::string render_scenario, render_size, render_view = "map", render_out;
  double render_at = 0.0;
  CLI::App* render = app.add_subcommand("render", "Render one off-screen snapshot of a scenario at a time");
  render->add_option("scenario", render_scenario, "Scenario YAML file")->required();
  render->add_option("--at", render_at, "Simulated time of the snapshot, s")->required();
  render->add_option("--size", render_size, "Image size WxH (default the scenario's, 1024x1024)");
  render->add_option("--view", render_view, "map, or robot (the notes' LPS view: robot-centred, x up)")->capture_default_str();
  render->add_option("--out", render_out, "PNG file to write (default <scenario>-t<T>.png)");
  bool render_allow_large = false;
  render->add_flag("--allow-large", render_allow_large, "Render even when the run up to --at is over a day simulated");

  std::string map_world, map_out, map_format = "png";
  double map_resolution = 0.05;
  CLI::App* map = app.add_subcommand("map", "Write a world's map as a map_server map (YAML and PGM or PNG image)");
  map->add_option("world", map_world, "World file (driftlab's YAML, or a map_server map)")->required();
  map->add_option("--out", map_out, "The map's YAML file to write; its image goes beside it")->required();
  map->add_option("--resolution", map_resolution, "Cell size, m")->capture_default_str();
  map->add_option("--format", map_format, "png or pgm")->capture_default_str()->check(CLI::IsMember({"png", "pgm"}));

  std::string plot_dir, plot_format = "png";
  CLI::App* plot = app.add_subcommand(
      "plot", "Plots of a run folder (errors with ±2σ, NEES, trajectories) or of a sweep folder (each metric per combination)");
  plot->add_option("folder", plot_dir, "Run folder (driftlab run, replay) or sweep folder (driftlab sweep, merge)")->required();
  plot->add_option("--format", plot_format, "png, svg or pdf")->capture_default_str()->check(CLI::IsMember({"png", "svg", "pdf"}));

  std::string bench_scenario = "scenarios/quickstart.yaml";
  int repeats = 5;
  CLI::App* bench = app.add_subcommand("bench", "Real-time factor of a scenario and of the bare Bullet loop");
  bench->add_option("scenario", bench_scenario, "Scenario YAML file")->capture_default_str();
  bench->add_option("--repeat", repeats, "Runs of each; the median is reported")->capture_default_str()->check(CLI::Range(1, 1000));
  int sweep_runs = 0;
  bench->add_option("--sweep", sweep_runs, "Instead: a sweep of this many seeds on 1 and on 2 worker processes")
      ->check(CLI::Range(2, 100000));

  std::string completion_shell;
  CLI::App* completion = app.add_subcommand("completion", "Print a shell completion script (bash)");
  completion->add_option("shell", completion_shell, "bash")->required()->check(CLI::IsMember({"bash"}));
  completion->group("");  // hidden from --help; installed as share/bash-completion/completions/driftlab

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

  if (*completion) {
    std::fputs(bash_completion(app).c_str(), stdout);
    return kExitPassed;
  }
  const std::vector<CLI::App*> chosen = app.get_subcommands();  // the one parsed
  driftlab::begin_command_output(json ? driftlab::OutputMode::kJson : quiet ? driftlab::OutputMode::kQuiet
                                                                           : driftlab::OutputMode::kHuman,
                                 chosen.empty() ? "" : chosen.front()->get_name());
  int code = kExitBadInput;
  std::string error;
  try {
    std::optional<std::uint64_t> seed;
    if (!seed_text.empty()) seed = driftlab::parse_seed(seed_text, "--seed");
    if (*run) code = run_command(scenario_path, seed, run_sets, out_dir, run_record, run_bag, run_allow_large);
    if (*replay) code = driftlab::replay_command(replay_config, replay_out, replay_allow_large);
    if (*umbmark) code = driftlab::umbmark_command(umbmark_scenario, umbmark_from, umbmark_side, umbmark_runs, umbmark_wheelbase);
    if (*fit) {
      code = driftlab::fit_command(fit_config, fit_settings,
                                   [](const std::vector<std::string>& arguments) { return run_plot_script("fit", arguments); });
    }
    if (*sweep) code = driftlab::sweep_command(sweep_options);
    if (*merge) code = driftlab::merge_command(merge_dirs, merge_out, merge_junit, merge_check);
    if (*compare) code = driftlab::compare_command(compare_a, compare_b);
    if (*calibrate) {
      code = calibrate_command(calibrate_scenario, trials, surface, range_pairs, range_nominal, turn_pairs, turn_nominal);
    }
    if (*plot) code = plot_command(plot_dir, plot_format);
    if (*map) code = driftlab::map_command(map_world, map_out, map_resolution, map_format);
    if (*render) code = render_command(render_scenario, render_at, render_size, render_view, render_out, render_allow_large);
    if (*bench && sweep_runs > 0) code = driftlab::run_sweep_bench(bench_scenario, sweep_runs, repeats);
    else if (*bench) code = driftlab::run_bench(bench_scenario, repeats);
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
  driftlab::end_command_output(code, error);
  return code;
}
