// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_folder.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/config/json_text.h"
#include "sim/config/yaml_reader.h"
#include "sim/session/owned_folder.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

std::string proportion_json(const Proportion& p) {
  return "{\"successes\": " + std::to_string(p.successes) + ", \"trials\": " + std::to_string(p.trials) +
         ", \"rate\": " + json_number(p.rate) + ", \"wilson95\": [" + json_number(p.low) + ", " + json_number(p.high) +
         "]}";
}

std::string summary_json(const SampleSummary& s) {
  return "{\"count\": " + std::to_string(s.count) + ", \"non_finite\": " + std::to_string(s.non_finite) +
         ", \"mean\": " + json_number(s.mean) + ", \"mean_t95\": [" + json_number(s.mean_low) + ", " +
         json_number(s.mean_high) + "], \"sd\": " + json_number(s.standard_deviation) +
         ", \"median\": " + json_number(s.median) + ", \"p5\": " + json_number(s.p5) + ", \"p95\": " +
         json_number(s.p95) + ", \"min\": " + json_number(s.min) + ", \"max\": " + json_number(s.max) + "}";
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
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

std::string sweep_plan_json(const SweepPlan& plan) {
  std::string out = "{\"scenario_file\": " + json_string(plan.scenario_file) +
                    ", \"scenario_digest\": " + json_string(plan.scenario_digest) +
                    ", \"seeds\": " + json_string(plan.seeds_text()) + ", \"set\": [";
  for (std::size_t i = 0; i < plan.sets.size(); ++i) out += (i ? ", " : "") + json_string(plan.sets[i].describe());
  out += "], \"grid\": [";
  for (std::size_t i = 0; i < plan.grid.size(); ++i) {
    out += std::string(i ? ", " : "") + "{\"key\": " + json_string(plan.grid[i].key) + ", \"values\": [";
    for (std::size_t j = 0; j < plan.grid[i].values.size(); ++j) out += (j ? ", " : "") + json_string(plan.grid[i].values[j]);
    out += "]}";
  }
  out += "]";
  if (plan.shard_count > 1) out += ", \"shard\": \"" + std::to_string(plan.shard_index) + "/" + std::to_string(plan.shard_count) + "\"";
  return out + "}";
}

std::string sweep_json(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                       const std::vector<CombinationAggregate>& combinations,
                       const std::vector<SweepExpectationOutcome>& outcomes) {
  std::ostringstream out;
  out << "{\n  \"scenario\": " << json_string(scenario.name) << ",\n";
  out << "  \"plan\": " << sweep_plan_json(plan) << ",\n";
  out << "  \"runs\": " << records.size() << ",\n";
  out << "  \"combinations\": [";
  for (std::size_t i = 0; i < combinations.size(); ++i) {
    const CombinationAggregate& c = combinations[i];
    out << (i ? "," : "") << "\n    {\"index\": " << c.index << ", \"values\": {";
    for (std::size_t v = 0; v < c.values.size(); ++v) {
      out << (v ? ", " : "") << json_string(c.values[v].key) << ": " << json_string(c.values[v].value);
    }
    out << "}, \"runs\": " << c.runs << ", \"errors\": " << c.errors << ", \"tipped\": " << c.tipped
        << ",\n     \"passed\": " << proportion_json(c.passed) << ",\n     \"estimators\": {";
    for (std::size_t e = 0; e < c.estimators.size(); ++e) {
      const EstimatorAggregate& a = c.estimators[e];
      out << (e ? "," : "") << "\n       " << json_string(a.name) << ": {";
      std::string sep;
      if (a.has_thresholds) {
        out << "\"success\": " << proportion_json(a.success);
        sep = ", ";
      }
      if (a.localizes) {
        out << sep << "\"converged\": " << proportion_json(a.converged);
        sep = ", ";
      }
      if (a.has_nees) {
        const NeesConsistency& n = a.nees;
        out << sep << "\"nees\": {\"runs\": " << n.runs << ", \"mean\": " << json_number(n.mean)
            << ", \"band95\": [" << json_number(n.band_low) << ", " << json_number(n.band_high)
            << "], \"verdict\": " << json_string(n.verdict) << ", \"final_mean\": " << json_number(n.final_mean)
            << ", \"final_verdict\": " << json_string(n.final_verdict) << "}";
        sep = ", ";
      }
      out << sep << "\"metrics\": {";
      for (std::size_t m = 0; m < a.metrics.size(); ++m) {
        out << (m ? "," : "") << "\n         " << json_string(a.metrics[m].metric) << ": " << summary_json(a.metrics[m].summary);
      }
      out << "}}";
    }
    out << "}}";
  }
  out << "\n  ],\n  \"expect_sweep\": [";
  bool all_passed = true;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const SweepExpectationOutcome& o = outcomes[i];
    all_passed = all_passed && o.passed;
    out << (i ? "," : "") << "\n    {\"name\": " << json_string(o.expectation.name()) << ", \"combination\": " << o.combination
        << ", \"value\": " << json_number(o.value) << ", \"interval\": [" << json_number(o.low) << ", "
        << json_number(o.high) << "], \"judged_by\": " << json_string(o.interval) << ", \"min\": "
        << (o.expectation.min ? json_number(*o.expectation.min) : "null")
        << ", \"max\": " << (o.expectation.max ? json_number(*o.expectation.max) : "null")
        << ", \"passed\": " << (o.passed ? "true" : "false") << "}";
  }
  out << (outcomes.empty() ? "],\n" : "\n  ],\n");
  out << "  \"expect_sweep_passed\": " << (outcomes.empty() ? "null" : all_passed ? "true" : "false") << "\n}\n";
  return out.str();
}

std::string sweep_csv(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records) {
  std::string text = sweep_csv_header(plan, names_of(scenario)) + "\n";
  for (const RunRecord& r : records) text += sweep_csv_row(plan, r) + "\n";
  return text;
}

std::string sweep_junit(const SweepPlan& plan, const Scenario& scenario, const std::vector<RunRecord>& records,
                        const std::vector<SweepExpectationOutcome>& outcomes) {
  std::size_t errors = 0, failures = 0;
  for (const RunRecord& r : records) errors += !r.ok();
  for (const auto& o : outcomes) failures += !o.passed;
  const std::string name = xml_escape(scenario.name);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"driftlab sweep " << name << "\" tests=\"" << records.size() + outcomes.size()
      << "\" failures=\"" << failures << "\" errors=\"" << errors << "\">\n";
  out << "  <testsuite name=\"" << name << ".runs\" tests=\"" << records.size() << "\" failures=\"0\" errors=\"" << errors << "\">\n";
  for (const RunRecord& r : records) {
    std::string label = "seed " + std::to_string(r.run.seed);
    for (const ScenarioOverride& o : plan.grid_values(r.run.combination)) label += " " + o.describe();
    out << "    <testcase classname=\"" << name << ".runs\" name=\"" << xml_escape(label) << "\">";
    if (!r.ok()) {
      out << "<error message=\"" << xml_escape(r.status == "tipped" ? "the robot tipped over; the run stopped" : r.status) << "\"/>";
    }
    if (r.thresholds_missed > 0) {
      out << "<system-out>" << r.thresholds_missed << " expect: threshold(s) missed; driftlab run "
          << xml_escape(plan.scenario_file) << " --seed " << r.run.seed << " shows which</system-out>";
    }
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n";
  out << "  <testsuite name=\"" << name << ".expect_sweep\" tests=\"" << outcomes.size() << "\" failures=\"" << failures
      << "\" errors=\"0\">\n";
  for (const auto& o : outcomes) {
    std::string label = o.expectation.name();
    if (!o.combination_text.empty()) label += " [" + o.combination_text + "]";
    out << "    <testcase classname=\"" << name << ".expect_sweep\" name=\"" << xml_escape(label) << "\">";
    if (!o.passed) out << "<failure message=\"" << xml_escape(o.describe()) << "\"/>";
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
  const YAML::Node root = load_yaml_file(json_file);  // JSON is YAML
  SweepFolderContents contents;
  YamlMap top(root, json_file, "");
  YamlMap plan(top.value("plan"), json_file, "plan");
  SweepPlan& p = contents.plan;
  p.scenario_file = plan.required_string("scenario_file");
  p.scenario_digest = plan.required_string("scenario_digest");
  p.seeds = parse_seeds(plan.required_string("seeds"), json_file + ": plan.seeds");
  for (const YAML::Node& set : plan.sequence("set")) p.sets.push_back(parse_override(set.as<std::string>(), json_file + ": plan.set"));
  for (const YAML::Node& axis : plan.sequence("grid")) {
    YamlMap a(axis, json_file, "plan.grid");
    GridAxis g;
    g.key = a.required_string("key");
    for (const YAML::Node& value : a.sequence("values")) g.values.push_back(value.as<std::string>());
    a.finish();
    p.grid.push_back(g);
  }
  if (plan.has("shard")) {
    std::tie(p.shard_index, p.shard_count) = parse_shard(plan.required_string("shard"), json_file + ": plan.shard");
  }
  plan.finish();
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
  if (header != sweep_csv_header(p, contents.estimator_names)) {
    throw ConfigError({csv_file, 1, 1}, "the header row is not that of this sweep's plan (" + json_file + ")");
  }
  std::string row;
  for (int line = 2; std::getline(csv, row); ++line) {
    if (row.empty()) continue;
    RunRecord r = parse_sweep_csv_row(p, contents.estimator_names, row, csv_file, line);
    if (!p.in_shard(r.run.index)) throw ConfigError({csv_file, line, 1}, "run " + std::to_string(r.run.index) + " is not in this shard");
    if (!contents.records.empty() && r.run.index <= contents.records.back().run.index) {
      throw ConfigError({csv_file, line, 1}, "rows must be in ascending run order, without repeats");
    }
    contents.records.push_back(r);
  }
  return contents;
}

}  // namespace driftlab
