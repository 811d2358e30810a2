// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_folder.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "estimators/trajectory_metrics.h"
#include "sim/config/build_info.h"
#include "sim/config/json_text.h"
#include "sim/config/xml_text.h"
#include "sim/session/expectations.h"
#include "sim/session/owned_folder.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

JsonValue proportion_json(const Proportion& p) {
  return {{"successes", p.successes}, {"trials", p.trials}, {"rate", json_number(p.rate)},
          {"wilson95", {json_number(p.low), json_number(p.high)}}};
}

JsonValue summary_json(const SampleSummary& s) {
  return {{"count", s.count},
          {"non_finite", s.non_finite},
          {"mean", json_number(s.mean)},
          {"mean_t95", {json_number(s.mean_low), json_number(s.mean_high)}},
          {"sd", json_number(s.standard_deviation)},
          {"median", json_number(s.median)},
          {"p5", json_number(s.p5)},
          {"p95", json_number(s.p95)},
          {"min", json_number(s.min)},
          {"max", json_number(s.max)}};
}

std::vector<std::string> names_of(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& e : scenario.estimators) names.push_back(e.name);
  return names;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write file");
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path.string(), 0, 0}, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path normalized(const std::string& dir) {
  fs::path target = fs::path(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  if (target.empty()) throw std::runtime_error("the sweep folder path is empty");
  return target;
}

}  // namespace

JsonValue sweep_plan_value(const SweepPlan& plan) {
  JsonValue out = {{"scenario_file", plan.scenario_file}, {"scenario_digest", plan.scenario_digest}, {"seeds", plan.seeds_text()}};
  JsonValue sets = JsonValue::array();
  for (const ScenarioOverride& set : plan.sets) sets.push_back(set.describe());
  out["set"] = sets;
  JsonValue grid = JsonValue::array();
  for (const GridAxis& axis : plan.grid) grid.push_back({{"key", axis.key}, {"values", axis.values}});
  out["grid"] = grid;
  if (plan.shard_count > 1) out["shard"] = std::to_string(plan.shard_index) + "/" + std::to_string(plan.shard_count);
  if (plan.bags) out["bags"] = true;  // only then: a sweep without bags writes what it always has
  if (plan.bags && plan.bag_ending == ".mcap") out["bag_format"] = "mcap";
  return out;
}

std::string sweep_bag_file(const SweepPlan& plan, const SweepRun& run) { return sweep_bag_name(plan, run) + plan.bag_ending; }

std::string sweep_bag_name(const SweepPlan& plan, const SweepRun& run) {
  const std::string seed = "seed" + std::to_string(run.seed);
  return plan.combination_count() > 1 ? "combination" + std::to_string(run.combination + 1) + "-" + seed : seed;
}

std::string sweep_plan_json(const SweepPlan& plan) { return json_line(sweep_plan_value(plan)); }

std::string sweep_json(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                       const std::vector<CombinationAggregate>& combinations,
                       const std::vector<SweepExpectationOutcome>& outcomes) {
  JsonValue out = {{"schema_version", kJsonSchemaVersion},
                   {"driftlab_version", driftlab_version()},
                   {"driftlab_revision", driftlab_revision()},
                   {"scenario", scenario.name},
                   {"plan", sweep_plan_value(plan)},
                   {"runs", records.size()}};
  JsonValue combination_list = JsonValue::array();
  for (const CombinationAggregate& c : combinations) {
    JsonValue values = JsonValue::object();
    for (const ScenarioOverride& v : c.values) values[v.key] = v.value;
    JsonValue estimators = JsonValue::object();
    for (const EstimatorAggregate& a : c.estimators) {
      JsonValue e = JsonValue::object();
      if (a.has_thresholds) e["success"] = proportion_json(a.success);
      if (a.localizes) e["converged"] = proportion_json(a.converged);
      if (a.has_nees) {
        const NeesConsistency& n = a.nees;
        e["nees"] = {{"runs", n.runs},
                     {"mean", json_number(n.mean)},
                     {"band95", {json_number(n.band_low), json_number(n.band_high)}},
                     {"verdict", n.verdict},
                     {"final_mean", json_number(n.final_mean)},
                     {"final_verdict", n.final_verdict}};
      }
      JsonValue metrics = JsonValue::object();
      for (const auto& m : a.metrics) metrics[m.metric] = summary_json(m.summary);
      e["metrics"] = metrics;
      estimators[a.name] = e;
    }
    combination_list.push_back({{"index", c.index},
                                {"values", values},
                                {"runs", c.runs},
                                {"errors", c.errors},
                                {"tipped", c.tipped},
                                {"passed", proportion_json(c.passed)},
                                {"estimators", estimators}});
  }
  out["combinations"] = combination_list;
  JsonValue bounds = JsonValue::array();
  bool all_passed = true;
  for (const SweepExpectationOutcome& o : outcomes) {
    all_passed = all_passed && o.passed;
    bounds.push_back({{"name", o.expectation.name()},
                      {"combination", o.combination},
                      {"value", json_number(o.value)},
                      {"interval", {json_number(o.low), json_number(o.high)}},
                      {"judged_by", o.interval},
                      {"min", o.expectation.min ? json_number(*o.expectation.min) : JsonValue()},
                      {"max", o.expectation.max ? json_number(*o.expectation.max) : JsonValue()},
                      {"prove", o.expectation.prove},
                      {"detectable_80", json_number(o.detectable_80)},
                      {"detectable_80_below", json_number(o.detectable_80_below)},
                      {"detectable_share_80", json_number(o.detectable_share_80)},
                      {"passed", o.passed}});
  }
  out["expect_sweep"] = bounds;
  out["expect_sweep_passed"] = outcomes.empty() ? JsonValue() : JsonValue(all_passed);
  return json_document(out);
}

std::string sweep_csv(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records) {
  std::string text = sweep_csv_header(plan, names_of(scenario)) + "\n";
  for (const RunRecord& r : records) text += sweep_csv_row(plan, r) + "\n";
  return text;
}

namespace {

// A word as a POSIX shell reads it back: bare when it is safe, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                            "0123456789_-+=.,/:@%") == std::string::npos;
  if (safe) return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string reproduce_command(const SweepPlan& plan, const RunRecord& r) {
  std::string command = "driftlab run " + shell_word(plan.scenario_file) + " --seed " + std::to_string(r.run.seed);
  for (const ScenarioOverride& o : plan.sets) command += " --set " + shell_word(o.describe());
  for (const ScenarioOverride& o : plan.grid_values(r.run.combination)) command += " --set " + shell_word(o.describe());
  return command;
}

// The run's missed `expect:` bounds on estimators, each with its value, from
// the record's metrics (so a merged sweep names them too): "gaussian.ate_rmse_m
// = 0.34, expected <= 0.3 (x.yaml:85:5)"; the goals' are counted, not named.
std::string missed_thresholds(const Scenario& scenario, const RunRecord& r) {
  std::string text;
  int named = 0;
  const auto& names = TrajectoryMetrics::names();
  for (const Expectation& e : scenario.expectations) {
    for (const EstimatorRecord& estimator : r.estimators) {
      if (estimator.name != e.estimator) continue;
      for (std::size_t m = 0; m < names.size() && m < estimator.metrics.size(); ++m) {
        if (names[m] != e.metric) continue;
        ExpectationOutcome outcome{e, estimator.metrics[m], false};
        outcome.passed = std::isfinite(outcome.value) && (!e.min || outcome.value >= *e.min) && (!e.max || outcome.value <= *e.max);
        if (outcome.passed) continue;
        text += (named++ ? "; " : "") + outcome.describe();
      }
    }
  }
  if (r.thresholds_missed > named) text += (named ? "; and " : "") + std::to_string(r.thresholds_missed - named) + " of its goals";
  return text;
}

std::string junit_seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", seconds);
  return text;
}

}  // namespace

std::string sweep_junit(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                        const std::vector<SweepExpectationOutcome>& outcomes) {
  std::size_t errors = 0, failures = 0;
  double total_s = 0.0;
  for (const RunRecord& r : records) {
    errors += !r.ok();
    total_s += r.wall_time_s;
  }
  // A shard holds part of the sweep: its bounds are judged when the shards are
  // merged, so here they are skipped, never failed (nor passed).
  const bool shard = plan.shard_count > 1;
  for (const auto& o : outcomes) failures += !shard && !o.passed;
  const std::string name = xml_escape(scenario.name);
  // Wall times are measured by the workers of this process; a merged sweep
  // has none (sweep.csv does not keep them), and its time attributes say 0.
  const std::string time = " time=\"" + junit_seconds(total_s) + "\"";
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"driftlab sweep " << name << "\" tests=\"" << records.size() + outcomes.size()
      << "\" failures=\"" << failures << "\" errors=\"" << errors << "\"" << time << ">\n";
  out << "  <testsuite name=\"" << name << ".runs\" tests=\"" << records.size() << "\" failures=\"0\" errors=\"" << errors
      << "\"" << time << ">\n";
  out << "    <properties>\n"
      << "      <property name=\"driftlab_version\" value=\"" << xml_escape(driftlab_version()) << "\"/>\n"
      << "      <property name=\"driftlab_revision\" value=\"" << xml_escape(driftlab_revision()) << "\"/>\n"
      << "      <property name=\"scenario_file\" value=\"" << xml_escape(plan.scenario_file) << "\"/>\n"
      << "      <property name=\"seeds\" value=\"" << xml_escape(plan.seeds_text()) << "\"/>\n"
      << "    </properties>\n";
  for (const RunRecord& r : records) {
    std::string label = "seed " + std::to_string(r.run.seed);
    for (const ScenarioOverride& o : plan.grid_values(r.run.combination)) label += " " + o.describe();
    out << "    <testcase classname=\"" << name << ".runs\" name=\"" << xml_escape(label) << "\" time=\""
        << junit_seconds(r.wall_time_s) << "\">";
    if (!r.ok()) {
      out << "<error message=\"" << xml_escape(r.status == "tipped" ? "the robot tipped over; the run stopped" : r.status) << "\"/>";
    }
    if (!r.ok() || r.thresholds_missed > 0) {
      out << "<system-out>";
      if (r.thresholds_missed > 0) {
        out << r.thresholds_missed << " expect: threshold(s) missed: " << xml_escape(missed_thresholds(scenario, r)) << ". ";
      }
      out << "Reproduce: " << xml_escape(reproduce_command(plan, r)) << "</system-out>";
    }
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n";
  out << "  <testsuite name=\"" << name << ".expect_sweep\" tests=\"" << outcomes.size() << "\" failures=\"" << failures
      << "\" errors=\"0\"" << (shard ? " skipped=\"" + std::to_string(outcomes.size()) + "\"" : std::string()) << " time=\"0.000\">\n";
  for (const auto& o : outcomes) {
    std::string label = o.expectation.name();
    if (!o.combination_text.empty()) label += " [" + o.combination_text + "]";
    out << "    <testcase classname=\"" << name << ".expect_sweep\" name=\"" << xml_escape(label) << "\" time=\"0.000\">";
    if (shard) out << "<skipped message=\"a shard is judged when the shards are merged (driftlab merge --check)\"/>";
    if (!shard && !o.passed) out << "<failure message=\"" << xml_escape(o.describe()) << "\"/>";
    out << "<system-out>" << xml_escape(o.describe()) << "</system-out>";  // the value, its interval and the gate's power
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

constexpr char kSweepFolderKind[] = "sweep folder";

std::string sweep_staging_dir(const std::string& dir) { return normalized(dir).string() + ".partial"; }

std::string prepare_sweep_staging(const std::string& dir, const SweepPlan& plan, SweepStart start) {
  const fs::path target = normalized(dir);
  check_replaceable(target, kSweepFolderKind);
  const fs::path staging = sweep_staging_dir(dir);
  const std::string plan_text = sweep_plan_json(plan) + "\n";
  std::error_code error;
  const bool interrupted = fs::exists(staging, error);
  if (interrupted && !fs::exists(staging / "plan.json", error)) {
    throw std::runtime_error(staging.string() + ": exists and is not an interrupted driftlab sweep (no plan.json); "
                             "refusing to use it");
  }
  std::size_t finished = 0;
  if (interrupted) {
    for (fs::directory_iterator it(staging / "records", error), end; !error && it != end; it.increment(error)) ++finished;
  }
  if (start == SweepStart::kResume) {
    if (!interrupted) {
      throw std::runtime_error(staging.string() + ": no interrupted sweep to resume here (run without --resume)");
    }
    if (read_file(staging / "plan.json") != plan_text) {
      throw std::runtime_error(staging.string() + "/plan.json: the interrupted sweep had another plan (scenario, "
                               "seeds, --set, --grid or --shard differ); give its arguments, or --restart to start over");
    }
  } else if (start == SweepStart::kFresh && finished > 0) {
    throw std::runtime_error(staging.string() + ": an interrupted sweep left " + std::to_string(finished) +
                             " finished runs here; continue it with --resume, or discard them with --restart");
  } else if (interrupted) {
    fs::remove_all(staging);
  }
  fs::create_directories(staging / "records");
  write_file(staging / "plan.json", plan_text);
  return (staging / "records").string();
}

void finish_sweep_folder(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  const fs::path target = normalized(dir);
  check_replaceable(target, kSweepFolderKind);
  const fs::path staging = sweep_staging_dir(dir);
  fs::create_directories(staging);
  for (const auto& [name, text] : files) write_file(staging / name, text);
  fs::remove_all(staging / "records");
  fs::remove(staging / "plan.json");
  write_owned_marker(staging, kSweepFolderKind);
  replace_owned_folder(staging, target, kSweepFolderKind);
}

SweepFolderContents read_sweep_folder(const std::string& dir) {
  const fs::path folder = normalized(dir);
  const std::string json_file = (folder / "sweep.json").string();
  const JsonValue root = read_json_file(json_file);
  SweepFolderContents contents;
  const JsonValue& version = json_member(root, "schema_version", "number", json_file, "");
  if (!version.is_number_integer() || version.get<int>() < 1 || version.get<int>() > kJsonSchemaVersion) {
    throw ConfigError({json_file, 0, 0}, "schema_version " + version.dump() + " is not one this driftlab reads (1 to " +
                                             std::to_string(kJsonSchemaVersion) + "): written by a newer driftlab?");
  }
  const JsonValue& plan = json_member(root, "plan", "object", json_file, "");
  SweepPlan& p = contents.plan;
  p.scenario_file = json_member(plan, "scenario_file", "string", json_file, "plan").get<std::string>();
  p.scenario_digest = json_member(plan, "scenario_digest", "string", json_file, "plan").get<std::string>();
  p.seeds = parse_seeds(json_member(plan, "seeds", "string", json_file, "plan").get<std::string>(), json_file + ": plan.seeds");
  for (const JsonValue& set : json_member(plan, "set", "array", json_file, "plan")) {
    if (!set.is_string()) throw ConfigError({json_file, 0, 0}, "plan.set must hold strings");
    p.sets.push_back(parse_override(set.get<std::string>(), json_file + ": plan.set"));
  }
  for (const JsonValue& axis : json_member(plan, "grid", "array", json_file, "plan")) {
    GridAxis g;
    g.key = json_member(axis, "key", "string", json_file, "plan.grid").get<std::string>();
    for (const JsonValue& value : json_member(axis, "values", "array", json_file, "plan.grid")) {
      if (!value.is_string()) throw ConfigError({json_file, 0, 0}, "plan.grid.values must hold strings");
      g.values.push_back(value.get<std::string>());
    }
    p.grid.push_back(g);
  }
  if (plan.contains("shard")) {
    std::tie(p.shard_index, p.shard_count) =
        parse_shard(json_member(plan, "shard", "string", json_file, "plan").get<std::string>(), json_file + ": plan.shard");
  }
  if (plan.contains("bags")) p.bags = json_member(plan, "bags", "boolean", json_file, "plan").get<bool>();
  if (plan.contains("bag_format")) {
    if (json_member(plan, "bag_format", "string", json_file, "plan").get<std::string>() != "mcap") {
      throw ConfigError({json_file, 0, 0}, "plan.bag_format must be mcap (a ROS 1 sweep's bags say nothing)");
    }
    p.bag_ending = ".mcap";
  }
  try {
    p.check_size();
  } catch (const ConfigError& e) {
    throw ConfigError({json_file + ": plan", 0, 0}, e.message());
  }

  const std::string csv_file = (folder / "sweep.csv").string();
  std::istringstream csv(read_file(csv_file));
  std::string header;
  if (!std::getline(csv, header)) throw ConfigError({csv_file, 1, 1}, "empty file: expected the header row");
  // Estimator names: the columns <name>.thresholds_missed after the fixed ones.
  const std::vector<std::string> columns = split_csv_row(header);
  const std::string suffix = ".thresholds_missed";
  for (const std::string& column : columns) {
    if (column.size() > suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0) {
      contents.estimator_names.push_back(column.substr(0, column.size() - suffix.size()));
    }
  }
  // A folder kept from before degenerate_covariance_samples reads with it NaN, so an old baseline still compares.
  std::vector<std::string> metrics = TrajectoryMetrics::names();
  if (header != sweep_csv_header(p, contents.estimator_names, metrics)) metrics = metrics_before_degenerate_count();
  if (header != sweep_csv_header(p, contents.estimator_names, metrics)) {
    throw ConfigError({csv_file, 1, 1}, "the header row is not that of this sweep's plan (" + json_file + ")");
  }
  std::string row;
  for (int line = 2; std::getline(csv, row); ++line) {
    if (row.empty()) continue;
    RunRecord r = parse_sweep_csv_row(p, contents.estimator_names, row, csv_file, line, metrics);
    if (!p.in_shard(r.run.index)) throw ConfigError({csv_file, line, 1}, "run " + std::to_string(r.run.index) + " is not in this shard");
    if (!contents.records.empty() && r.run.index <= contents.records.back().run.index) {
      throw ConfigError({csv_file, line, 1}, "rows must be in ascending run order, without repeats");
    }
    contents.records.push_back(r);
  }
  return contents;
}

}  // namespace driftlab
