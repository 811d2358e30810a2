// SPDX-License-Identifier: Apache-2.0
#include "tools/sweep_commands.h"

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "sim/config/config_error.h"
#include "sim/logs/run_bag.h"
#include "sim/run/run_cost.h"
#include "sim/run/scenario.h"
#include "sim/session/owned_folder.h"
#include "sim/sweep/sweep_aggregate.h"
#include "sim/sweep/sweep_compare.h"
#include "sim/sweep/sweep_executor.h"
#include "sim/sweep/sweep_expectations.h"
#include "sim/sweep/shard_merge.h"
#include "sim/sweep/sweep_folder.h"
#include "sim/sweep/sweep_scenarios.h"
#include "tools/output_file.h"
#include "tools/command_output.h"
#include "tools/progress_bar.h"

namespace driftlab {

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr std::uint64_t kDefaultSeedCount = 10;

// The metrics the summary table shows; sweep.json has them all.
const char* const kTableMetrics[] = {"ate_rmse_m", "final_position_error_m", "max_position_error_m", "nees_mean",
                                     "convergence_time_s", "ate_after_convergence_m"};

std::string reproduce_command(const SweepPlan& plan, const RunRecord& r) {
  std::string command = "driftlab run " + plan.scenario_file + " --seed " + std::to_string(r.run.seed);
  for (const ScenarioOverride& o : plan.overrides(r.run.combination)) command += " --set '" + o.describe() + "'";
  return command;
}

void print_summary(const SweepPlan& plan, const std::vector<RunRecord>& records,
                   const std::vector<CombinationAggregate>& combinations,
                   const std::vector<SweepExpectationOutcome>& outcomes, bool check) {
  for (const CombinationAggregate& c : combinations) {
    std::string values;
    for (const ScenarioOverride& o : c.values) values += (values.empty() ? "" : ", ") + o.describe();
    if (combinations.size() > 1 || !values.empty()) {
      std::printf("combination %zu of %zu: %s\n", c.index + 1, plan.combination_count(), values.c_str());
    }
    std::printf("%zu runs: %zu passed every threshold, %.3f [%.3f, %.3f] (Wilson 95%%); %zu errors, %zu tipped\n", c.runs,
                c.passed.successes, c.passed.rate, c.passed.low, c.passed.high, c.errors, c.tipped);
    std::printf("  %-18s %-24s %-32s %11s %11s\n", "estimator", "metric", "mean [95% interval, t]", "median", "p95");
    for (const EstimatorAggregate& a : c.estimators) {
      for (const MetricAggregate& m : a.metrics) {
        bool shown = false;
        for (const char* name : kTableMetrics) shown = shown || m.metric == name;
        if (!shown) continue;
        const SampleSummary& s = m.summary;
        char interval[64];
        std::snprintf(interval, sizeof interval, "%.4g [%.4g, %.4g]", s.mean, s.mean_low, s.mean_high);
        std::printf("  %-18s %-24s %-32s %11.4g %11.4g\n", a.name.c_str(), m.metric.c_str(), interval, s.median, s.p95);
      }
    }
    for (const EstimatorAggregate& a : c.estimators) {
      if (a.has_thresholds) {
        std::printf("  %s: its thresholds held in %zu of %zu runs, %.3f [%.3f, %.3f] (Wilson 95%%)\n", a.name.c_str(),
                    a.success.successes, a.success.trials, a.success.rate, a.success.low, a.success.high);
      }
      if (a.localizes) {
        std::printf("  %s: converged in %zu of %zu runs, %.3f [%.3f, %.3f] (Wilson 95%%)\n", a.name.c_str(),
                    a.converged.successes, a.converged.trials, a.converged.rate, a.converged.low, a.converged.high);
      }
      if (a.has_nees) {
        const NeesConsistency& n = a.nees;
        std::printf("  %s: NEES over time, mean of the runs %.4g (what nees_consistent judges), chi-square 95%% band [%.3f, %.3f] "
                    "for %zu runs x 3 dof: %s; NEES at the end, mean of the runs %.4g: %s\n",
                    a.name.c_str(), n.mean, n.band_low, n.band_high, n.runs, n.verdict.c_str(), n.final_mean,
                    n.final_verdict.c_str());
      }
    }
  }
  std::size_t listed = 0, not_passed = 0;
  for (const RunRecord& r : records) not_passed += !r.passed;
  for (const RunRecord& r : records) {
    if (r.passed || listed == 10) continue;
    ++listed;
    const std::string why = r.ok() ? std::to_string(r.thresholds_missed) + " threshold(s) missed" : r.status;
    std::printf("not passed: seed %" PRIu64 ": %s; to see it: %s\n", r.run.seed, why.c_str(),
                reproduce_command(plan, r).c_str());
  }
  if (not_passed > listed) std::printf("... and %zu more runs that did not pass (sweep.csv)\n", not_passed - listed);
  for (const auto& o : outcomes) {
    // Unchecked, a bound is reported as held or missed, never as PASSED or FAILED: that is the exit code's to say.
    std::string line = o.describe();
    if (!check) line = (o.passed ? "held (not checked): " : "missed (not checked): ") + line.substr(line.find(' ') + 1);
    std::printf("%s\n", line.c_str());
  }
}

}  // namespace

int finish_sweep(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                 const std::string& out_dir, const std::string& junit_file, bool check, bool quiet, double confidence) {
  // A report that names a failure fails the command (one verdict); a shard is judged once merged.
  check = check || (!junit_file.empty() && plan.shard_count == 1);
  const std::vector<CombinationAggregate> combinations = aggregate_sweep(plan, scenario, records);
  const std::vector<SweepExpectationOutcome> outcomes = check_sweep_expectations(scenario.sweep_expectations, combinations, confidence);
  finish_sweep_folder(out_dir, {{"sweep.json", sweep_json(plan, scenario, records, combinations, outcomes)},
                                {"sweep.csv", sweep_csv(plan, scenario, records)}});
  note_output_folder(out_dir);
  if (!junit_file.empty()) {
    write_output_file(junit_file, sweep_junit(plan, scenario, records, outcomes), kJunitSignature);
  }
  if (!quiet) print_summary(plan, records, combinations, outcomes, check);
  std::size_t errors = 0, missed = 0;
  for (const RunRecord& r : records) errors += r.status.rfind("error", 0) == 0;
  for (const auto& o : outcomes) missed += !o.passed;
  std::printf("sweep folder: %s\n", out_dir.c_str());
  if (errors > 0) {
    std::printf("FAILED %zu run(s) ended in an error\n", errors);
    return kExitFailed;
  }
  if (check && missed > 0) {
    std::printf("FAILED %zu of %zu expect_sweep bound(s) missed\n", missed, outcomes.size());
    return kExitFailed;
  }
  if (check) std::printf("expect_sweep: %zu of %zu held\n", outcomes.size(), outcomes.size());
  return kExitPassed;
}

namespace {

// A word as the shell reads it back: quoted unless it is plainly safe.
std::string shell_word(const std::string& word) {
  bool plain = !word.empty();
  for (const char c : word) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("-_./=,:+@%", c));
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The command that continues this sweep, for the signal handler to print.
std::string resume_command(const SweepCommandOptions& options, const std::string& out_dir) {
  std::string command = "driftlab sweep " + shell_word(options.scenario_file);
  if (!options.seeds.empty()) command += " --seeds " + shell_word(options.seeds);
  for (const std::string& set : options.sets) command += " --set " + shell_word(set);
  for (const std::string& axis : options.grid) command += " --grid " + shell_word(axis);
  if (!options.shard.empty()) command += " --shard " + shell_word(options.shard);
  return command + " --out " + shell_word(out_dir) + " --resume";
}

// Written by the handler with write(2) alone (async-signal-safe), then the
// signal's default action ends the process as the signal would have.
char interrupted_message[8192];
std::size_t interrupted_length = 0;

void on_interrupt(int signal_number) {
  [[maybe_unused]] const ssize_t written = ::write(2, interrupted_message, interrupted_length);
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

void print_resume_command_on_interrupt(const std::string& command) {
  const std::string text = "\ndriftlab sweep: interrupted; the finished runs are kept, continue with:\n  " + command + "\n";
  interrupted_length = std::min(text.size(), sizeof interrupted_message);
  std::memcpy(interrupted_message, text.data(), interrupted_length);
  ::signal(SIGINT, on_interrupt);
  ::signal(SIGTERM, on_interrupt);
}

// --bag: each run's bag written into the staging folder's bags/, renamed with it.
SweepResultKeeper bag_writer(const SweepPlan& plan, const std::string& out_dir) {
  const std::filesystem::path bags = std::filesystem::path(sweep_staging_dir(out_dir)) / kSweepBagsFolder;
  std::filesystem::create_directories(bags);
  return [bags, plan](const SweepRun& run, const Scenario& scenario, const RunResult& result) {
    write_run_bag((bags / sweep_bag_file(plan, run)).string(), scenario, result);
  };
}

// `--seeds auto[:CAP]`: seeds in batches (the scenario's expect_sweep.seeds,
// else 10, a batch) until every bound is decided either way, or CAP seeds
// (default 200) have run. Each look judges the bounds at 1 − 0.05/K
// confidence for the K looks the cap allows (Bonferroni across the looks), so
// the chance of any wrong verdict over the whole sequence stays under 5%.
struct SequentialSeeds {
  bool on = false;
  std::size_t batch = 10, cap = 200;
  std::size_t looks() const { return (cap + batch - 1) / batch; }
  double confidence() const { return 1.0 - 0.05 / static_cast<double>(looks()); }
};

SequentialSeeds sequential_seeds(const std::string& text, const Scenario& base) {
  SequentialSeeds s;
  if (text.rfind("auto", 0) != 0) return s;
  s.on = true;
  if (text != "auto") {
    const std::string cap = text.rfind("auto:", 0) == 0 ? text.substr(5) : "";
    char* end = nullptr;
    const unsigned long long value = std::strtoull(cap.c_str(), &end, 10);
    if (cap.empty() || *end != '\0' || value < 2 || value > 100000) {
      throw std::invalid_argument("--seeds " + text + ": auto, or auto:CAP with CAP a whole number from 2 to 100000");
    }
    s.cap = static_cast<std::size_t>(value);
  }
  s.batch = std::min<std::size_t>(base.sweep_seed_count ? base.sweep_seed_count : kDefaultSeedCount, s.cap);
  return s;
}

// Runs the looks of a sequential sweep into `out_dir` (each batch's staging
// afresh, the records kept) and finishes it as a sweep of seeds 1..N.
int run_sequential_sweep(const SweepCommandOptions& options, SweepPlan plan, const std::vector<Scenario>& combinations,
                         SweepExecutionOptions execution_options, const std::string& out_dir, const SequentialSeeds& sequential) {
  std::vector<RunRecord> records;
  std::size_t seeds = 0;
  double wall_s = 0.0;
  while (true) {
    SweepPlan batch = plan;
    batch.seeds.clear();
    for (std::size_t s = seeds + 1; s <= std::min(seeds + sequential.batch, sequential.cap); ++s) batch.seeds.push_back(s);
    execution_options.records_dir = prepare_sweep_staging(out_dir, batch, SweepStart::kRestart);
    const SweepExecution execution = execute_sweep(batch, combinations, execution_options);
    wall_s += execution.wall_time_s;
    records.insert(records.end(), execution.records.begin(), execution.records.end());
    seeds += batch.seeds.size();
    plan.seeds.clear();
    for (std::size_t s = 1; s <= seeds; ++s) plan.seeds.push_back(s);
    for (RunRecord& r : records) r.run = plan.run(r.run.combination * seeds + (r.run.seed - 1));  // seeds 1..N: seed s at s − 1
    std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) { return a.run.index < b.run.index; });
    const auto outcomes = check_sweep_expectations(combinations.front().sweep_expectations,
                                                   aggregate_sweep(plan, combinations.front(), records), sequential.confidence());
    std::size_t decided = 0;
    for (const auto& o : outcomes) decided += outcome_decided(o);
    std::printf("seeds 1..%zu: %zu of %zu bound(s) decided at %.4g%% (look %zu of at most %zu)\n", seeds, decided, outcomes.size(),
                100.0 * sequential.confidence(), (seeds + sequential.batch - 1) / sequential.batch, sequential.looks());
    std::fflush(stdout);
    if (decided == outcomes.size() || seeds >= sequential.cap) break;
  }
  const int code = finish_sweep(plan, combinations.front(), records, out_dir, options.junit_file, true, options.quiet,
                                sequential.confidence());
  std::printf("%zu runs in %.2f s on %d workers\n", records.size(), wall_s, execution_options.workers);
  return code;
}

// What of the sweep's cost is over its limits (empty: none), from the
// costliest combination's run, for every run of this shard: an upper bound.
std::string sweep_cost_excess_of(const SweepPlan& plan, const std::vector<Scenario>& combinations, bool bags, int workers) {
  RunCost worst;
  for (const Scenario& combination : combinations) {
    RunCost cost = estimate_run_cost(combination, bags);
    // A run's bag holds about what its recorded run folder would.
    if (bags) cost.sweep_record_bytes += cost.folder_bytes;
    if (cost.memory_bytes > worst.memory_bytes) worst.memory_bytes = cost.memory_bytes, worst.memory_driver = cost.memory_driver;
    worst.simulated_s = std::max(worst.simulated_s, cost.simulated_s);
    worst.physics_steps = std::max(worst.physics_steps, cost.physics_steps);
    worst.sweep_record_bytes = std::max(worst.sweep_record_bytes, cost.sweep_record_bytes);
  }
  const double runs = std::ceil(static_cast<double>(plan.run_count()) / plan.shard_count);
  return sweep_cost_excess(worst, runs, workers);
}

// --seeds auto's options, checked before any run.
void check_sequential(const SweepCommandOptions& options, const SweepPlan& plan, const Scenario& base) {
  if (!options.check) throw std::invalid_argument("--seeds auto decides the expect_sweep bounds: give --check");
  if (base.sweep_expectations.empty()) throw std::invalid_argument("--seeds auto: " + plan.scenario_file + " states no expect_sweep bounds");
  if (plan.shard_count > 1 || options.resume || options.restart || !options.baseline.empty() || options.bags) {
    throw std::invalid_argument("--seeds auto runs its own batches: not with --shard, --resume, --restart, --baseline or --bag");
  }
}

// --baseline's options, checked before any run: bad input, never a sweep's worth of work first.
void check_baseline(const SweepCommandOptions& options, const SweepPlan& plan, const Scenario& base) {
  if (!options.check) throw std::invalid_argument("sweep --baseline " + options.baseline + ": the comparison is judged by --check: give it");
  if (plan.shard_count > 1) throw std::invalid_argument("sweep --baseline judges a whole sweep, not one shard");
  if (base.compare_margins.empty()) {
    throw std::invalid_argument("sweep --baseline: " + plan.scenario_file + " states no expect_compare margins to check");
  }
  read_sweep_folder(options.baseline);
}

// The new sweep against the baseline, by the scenario's margins; its JUnit suite beside the sweep's own.
int judge_against_baseline(const SweepCommandOptions& options, const SweepPlan& plan, const std::string& out_dir) {
  CompareCommandOptions compare;
  compare.a = options.baseline;
  compare.b = out_dir;
  compare.check = true;
  compare.expect_file = plan.scenario_file;
  compare.junit_file = options.junit_file;
  compare.junit_beside_sweep = true;
  std::printf("against the baseline %s:\n", options.baseline.c_str());
  return compare_command(compare);
}

// The plan's combinations, each as the caller adjusts it (the Python module adds its estimators).
std::vector<Scenario> adjusted_combinations(const SweepPlan& plan, const SweepCommandOptions& options) {
  std::vector<Scenario> combinations = load_combinations(plan);
  if (options.adjust_scenario) {
    for (Scenario& combination : combinations) options.adjust_scenario(&combination);
  }
  return combinations;
}

}  // namespace

int sweep_command(const SweepCommandOptions& options) {
  SweepPlan plan;
  plan.set_scenario(options.scenario_file);
  plan.bags = options.bags;
  if (options.bag_format != "bag" && !options.bags) {
    std::fprintf(stderr, "driftlab sweep: --bag-format %s names the format of --bag's bags: give --bag too\n", options.bag_format.c_str());
    return kExitBadInput;
  }
  plan.bag_ending = options.bag_format == "mcap" ? ".mcap" : ".bag";
  for (const std::string& set : options.sets) plan.sets.push_back(parse_override(set, "--set"));
  for (const std::string& axis : options.grid) plan.grid.push_back(parse_grid_axis(axis, "--grid"));
  if (!options.shard.empty()) std::tie(plan.shard_index, plan.shard_count) = parse_shard(options.shard, "--shard");
  if (options.check && plan.shard_count > 1) {
    std::fprintf(stderr, "driftlab sweep: --check judges a whole sweep, not one shard: give it to driftlab merge\n");
    return kExitBadInput;
  }
  // Seeds default to the scenario's own claim (expect_sweep.seeds).
  Scenario base = load_scenario(plan.scenario_file, {}, plan.sets);
  if (options.adjust_scenario) options.adjust_scenario(&base);
  const std::uint64_t default_count = base.sweep_seed_count ? base.sweep_seed_count : kDefaultSeedCount;
  const SequentialSeeds sequential = sequential_seeds(options.seeds, base);
  if (sequential.on) check_sequential(options, plan, base);
  // A sequential sweep is sized, and costed, at its cap.
  plan.seeds = parse_seeds(sequential.on ? "1.." + std::to_string(sequential.cap)
                                         : options.seeds.empty() ? "1.." + std::to_string(default_count) : options.seeds,
                           "--seeds");
  plan.check_axes();
  plan.check_size();
  if (options.check && base.sweep_expectations.empty() && options.baseline.empty()) {
    std::fprintf(stderr, "driftlab sweep: --check: %s states no expect_sweep bounds to check\n", plan.scenario_file.c_str());
    return kExitBadInput;
  }
  if (!options.baseline.empty()) check_baseline(options, plan, base);
  const std::vector<Scenario> combinations = adjusted_combinations(plan, options);
  SweepExecutionOptions execution_options;
  execution_options.fork_hooks = options.fork_hooks;
  execution_options.on_progress = options.on_progress;
  execution_options.workers = options.workers > 0 ? options.workers : available_cores();
  if (!options.allow_large) {
    if (const std::string excess = sweep_cost_excess_of(plan, combinations, options.bags, execution_options.workers); !excess.empty()) {
      std::fprintf(stderr, "driftlab sweep: %s: %s; give --allow-large to run it anyway\n", plan.scenario_file.c_str(),
                   excess.c_str());
      return kExitBadInput;
    }
  }
  std::string out_dir = options.out_dir;
  if (out_dir.empty()) {
    out_dir = "runs/" + base.name + "-sweep";
    if (plan.shard_count > 1) out_dir += "-shard" + std::to_string(plan.shard_index) + "of" + std::to_string(plan.shard_count);
  }
  if (options.resume && options.restart) {
    std::fprintf(stderr, "driftlab sweep: --resume and --restart exclude each other\n");
    return kExitBadInput;
  }
  if (!options.junit_file.empty()) check_output_file(options.junit_file, kJunitSignature);
  // One sweep at a time writes OUT and OUT.partial.
  const FolderLock lock(out_dir, "sweep folder");
  if (sequential.on) return run_sequential_sweep(options, plan, combinations, execution_options, out_dir, sequential);
  if (options.handle_signals) print_resume_command_on_interrupt(resume_command(options, out_dir));
  execution_options.records_dir = prepare_sweep_staging(
      out_dir, plan, options.resume ? SweepStart::kResume : options.restart ? SweepStart::kRestart : SweepStart::kFresh);
  if (plan.bags) execution_options.keep_result = bag_writer(plan, out_dir);
  ProgressBar bar(stderr);
  if (!options.on_progress && !options.quiet && command_output_mode() == OutputMode::kHuman) execution_options.on_progress = [&](const SweepProgress& p) { bar.update(p); };
  std::printf("driftlab sweep: %s, %zu combination(s) x %zu seeds (%s)%s, %d worker process(es)\n",
              plan.scenario_file.c_str(), plan.combination_count(), plan.seeds.size(), plan.seeds_text().c_str(),
              plan.shard_count > 1 ? (", shard " + options.shard).c_str() : "", execution_options.workers);
  std::fflush(stdout);
  const SweepExecution execution = execute_sweep(plan, combinations, execution_options);
  bar.finish();
  int code = finish_sweep(plan, combinations.front(), execution.records, out_dir, options.junit_file, options.check,
                          options.quiet);
  if (!options.baseline.empty()) code = std::max(code, judge_against_baseline(options, plan, out_dir));  // the worse verdict
  const std::size_t made = execution.records.size() - execution.resumed;
  std::printf("%zu runs (%zu resumed) in %.2f s on %d workers: %.2f runs/s; the runs' own time %.2f s\n",
              execution.records.size(), execution.resumed, execution.wall_time_s, execution_options.workers,
              execution.wall_time_s > 0 ? made / execution.wall_time_s : 0.0, execution.runs_wall_time_s);
  return code;
}

int merge_command(const std::vector<std::string>& shard_dirs, std::string out_dir, const std::string& junit_file,
                  bool check) {
  const MergedSweep merged = merge_shards(shard_dirs);
  if (check && merged.combinations.front().sweep_expectations.empty()) {
    std::fprintf(stderr, "driftlab merge: --check: %s states no expect_sweep bounds to check\n",
                 merged.plan.scenario_file.c_str());
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = "runs/" + merged.combinations.front().name + "-sweep";
  for (const std::string& shard : shard_dirs) {
    if (same_or_inside(out_dir, shard) || same_or_inside(shard, out_dir)) {
      std::fprintf(stderr, "driftlab merge: --out %s would replace the shard %s it merges; give another --out\n",
                   out_dir.c_str(), shard.c_str());
      return kExitBadInput;
    }
  }
  if (!junit_file.empty()) check_output_file(junit_file, kJunitSignature);
  const FolderLock lock(out_dir, "sweep folder");
  std::printf("driftlab merge: %zu shards, %zu runs\n", shard_dirs.size(), merged.records.size());
  if (merged.plan.bags) {
    // Each shard's bags, copied: the shards are left as they are.
    const std::filesystem::path bags = std::filesystem::path(sweep_staging_dir(out_dir)) / kSweepBagsFolder;
    std::filesystem::create_directories(bags);
    for (const std::string& shard : shard_dirs) {
      std::error_code error;
      for (std::filesystem::directory_iterator it(std::filesystem::path(shard) / kSweepBagsFolder, error), end; !error && it != end;
           it.increment(error)) {
        if (it->path().extension() == merged.plan.bag_ending && it->is_regular_file()) {
          std::filesystem::copy_file(it->path(), bags / it->path().filename(), std::filesystem::copy_options::overwrite_existing);
        }
      }
    }
  }
  return finish_sweep(merged.plan, merged.combinations.front(), merged.records, out_dir, junit_file, check, false);
}

int compare_command(const CompareCommandOptions& options) {
  const bool check = options.check || !options.junit_file.empty();  // a report that says FAILED fails the command
  if (!options.junit_file.empty() && !options.junit_beside_sweep) check_output_file(options.junit_file, kJunitSignature);
  Comparison c = compare_folders(options.a, options.b);
  if (check) {
    if (!c.sweeps) throw std::invalid_argument("compare --check judges two sweep folders, not run folders");
    std::string expect_file = options.expect_file;
    std::vector<ScenarioOverride> sets;
    if (expect_file.empty()) {
      const SweepFolderContents candidate = read_sweep_folder(options.b);
      expect_file = candidate.plan.scenario_file;
      sets = candidate.plan.sets;
    }
    const Scenario scenario = load_scenario(expect_file, {}, sets);
    if (scenario.compare_margins.empty()) {
      throw std::invalid_argument("compare --check: " + expect_file + " states no expect_compare margins to check");
    }
    judge_margins(scenario.compare_margins, &c);
    if (!options.junit_file.empty()) {
      std::string report = comparison_junit(c, scenario.name);
      if (options.junit_beside_sweep) {
        std::ifstream in(options.junit_file, std::ios::binary);
        report.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        report.insert(report.rfind("</testsuites>"), comparison_junit_suite(c, scenario.name));
      }
      write_output_file(options.junit_file, report, kJunitSignature);
    }
  }
  std::printf("%s", c.report().c_str());
  note_output_value("comparison", c.json());
  if (!check) {
    if (!c.margins.empty()) std::printf("expect_compare: not checked (give --check)\n");
    return kExitPassed;
  }
  std::size_t passed = 0;
  for (const MarginJudgement& j : c.margins) passed += j.passed();
  if (!c.margins_hold()) {
    std::printf("FAILED %zu of %zu expect_compare margin(s)%s\n", c.margins.size() - passed, c.margins.size(),
                c.errors_b > 0 ? ", and runs of the candidate ended in an error" : "");
    return kExitFailed;
  }
  std::printf("expect_compare: %zu of %zu held\n", passed, c.margins.size());
  return kExitPassed;
}

}  // namespace driftlab
