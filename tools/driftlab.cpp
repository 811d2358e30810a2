// The driftlab command line.
//   driftlab run SCENARIO [--seed N] [--out DIR]   run, score, write a run folder
//   driftlab bench [SCENARIO] [--repeat N]         real-time factor against a bare loop
// Exit codes: 0 all thresholds hold, 1 a threshold was missed, 2 bad input or usage.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/config_error.h"
#include "sim/expectations.h"
#include "sim/run_folder.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "tools/bench.h"

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitThresholdMissed = 1;
constexpr int kExitBadInput = 2;

void print_table(const driftlab::RunResult& result) {
  std::printf("%-18s %9s %9s %9s %16s %9s %8s %6s\n", "estimator", "ATE m", "RPE m/m", "final m", "final heading",
              "max m", "NEES", "in95");
  for (const auto& estimate : result.estimates) {
    const auto& m = estimate.metrics;
    std::printf("%-18s %9.4f %9.4f %9.4f %7.4f rad %4.1f° %9.4f", estimate.name.c_str(), m.ate_rmse_m,
                m.rpe_trans_m_per_m, m.final_position_error_m, m.final_heading_error_rad,
                m.final_heading_error_rad * 180.0 / M_PI, m.max_position_error_m);
    if (std::isfinite(m.nees_mean)) {
      std::printf(" %8.2f %5.0f%%\n", m.nees_mean, 100.0 * m.in_95_ellipse_fraction);
    } else {
      std::printf(" %8s %6s\n", "-", "-");
    }
  }
}

int run_command(const std::string& scenario_path, std::optional<std::uint64_t> seed, std::string out_dir) {
  const driftlab::Scenario scenario = driftlab::load_scenario(scenario_path, seed);
  const driftlab::RunResult result = driftlab::run_scenario(scenario);
  const auto outcomes = driftlab::check_expectations(scenario.expectations, result);
  if (out_dir.empty()) out_dir = "runs/" + scenario.name + "-seed" + std::to_string(scenario.seed);
  driftlab::write_run_folder(out_dir, scenario, result, outcomes);

  std::printf("driftlab run: %s, seed %llu: %.1f s simulated in %.2f s (%.0fx real time), hash %016llx\n",
              scenario.name.c_str(), static_cast<unsigned long long>(result.seed), result.sim_time_s,
              result.wall_time_s, result.real_time_factor(),
              static_cast<unsigned long long>(result.trajectory_hash));
  print_table(result);
  int failed = 0;
  for (const auto& outcome : outcomes) {
    if (!outcome.passed) {
      std::printf("FAILED %s\n", outcome.describe().c_str());
      ++failed;
    }
  }
  if (result.robot_tipped) {
    std::printf("FAILED the robot tipped over at t = %.2f s; the run stopped there\n", result.sim_time_s);
    ++failed;
  }
  std::printf("thresholds: %zu of %zu held\n", outcomes.size() - (failed - (result.robot_tipped ? 1 : 0)),
              outcomes.size());
  std::printf("run folder: %s\n", out_dir.c_str());
  return failed ? kExitThresholdMissed : kExitPassed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"driftlab: a headless, deterministic test bed for differential-drive pose estimators"};
  app.require_subcommand(1);

  std::string scenario_path;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  CLI::App* run = app.add_subcommand("run", "Run a scenario, score every estimate and write a run folder");
  run->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  run->add_option("--seed", seed, "Replace the scenario's seed");
  run->add_option("--out", out_dir, "Run folder to write (default runs/<scenario>-seed<N>)");

  std::string bench_scenario = "scenarios/quickstart.yaml";
  int repeats = 5;
  CLI::App* bench = app.add_subcommand("bench", "Real-time factor of a scenario and of the bare Bullet loop");
  bench->add_option("scenario", bench_scenario, "Scenario YAML file")->capture_default_str();
  bench->add_option("--repeat", repeats, "Runs of each; the median is reported")->capture_default_str()->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "driftlab: %s (see driftlab --help)\n", e.what());
    return kExitBadInput;
  }

  try {
    if (*run) return run_command(scenario_path, seed, out_dir);
    if (*bench) return driftlab::run_bench(bench_scenario, repeats);
  } catch (const driftlab::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "driftlab: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitBadInput;
}
