// SPDX-License-Identifier: Apache-2.0
#include "tools/score_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/config/model_parameters.h"
#include "sim/config/nearest_name.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/log_text.h"

namespace driftlab {

namespace {

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const auto& [name, value] : score_values(TrajectoryScore{})) names.push_back(name);
  return names;
}

// The types the sweep's reader checks a claim against: an estimate with a covariance or without.
const EstimatorType* recorded_type(bool has_covariance) {
  static const EstimatorType kWith = [] {
    EstimatorType t;
    t.name = "the recorded estimate";
    t.localizes = EstimatorType::Localizes::kWhenSaid;
    return t;
  }();
  static const EstimatorType kWithout = [] {
    EstimatorType t = kWith;
    t.has_covariance = false;
    return t;
  }();
  return has_covariance ? &kWith : &kWithout;
}

}  // namespace

std::string ScoreBound::range_text() const {
  return min && max ? "in [" + shortest_text(*min) + ", " + shortest_text(*max) + "]"
         : min      ? ">= " + shortest_text(*min)
                    : "<= " + shortest_text(*max);
}

namespace {

// What reading one bounds file needs to know and collects.
struct BoundsReading {
  const std::string& path;
  const std::vector<ScoredEstimate>& estimates;
  std::vector<std::string> names;  // of the estimates
  bool scenario = false;           // the file is a scenario: bounds on estimates not scored are left out
  ScoreBounds bounds;

  bool scored(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }
  void left_out(const std::string& name, const char* block) {
    bounds.notes.push_back(std::string(block) + "." + name + " of " + path + " left out: " +
                           (name == "goals" ? "a scenario's goals are not a trajectory's" : "no estimate is scored as " + name));
  }
};

void read_run_bounds(YamlMap expect, BoundsReading* r) {
  const std::vector<std::string> metrics = metric_names();
  for (const std::string& name : expect.keys()) {
    if (r->scenario && !r->scored(name)) {
      r->left_out(name, "expect");
      continue;
    }
    if (!r->scored(name)) {
      const std::string near = nearest_name(name, r->names);
      expect.fail(name, "is not one of the estimates scored" + (near.empty() ? std::string() : "; did you mean " + near + "?"));
    }
    const auto index = static_cast<std::size_t>(std::find(r->names.begin(), r->names.end(), name) - r->names.begin());
    const bool localizes = r->estimates[index].localizes;
    YamlMap of = expect.map(name);
    for (const std::string& metric : of.keys()) {
      if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
        const std::string near = nearest_name(metric, metrics);
        of.fail(metric, "is not a metric of a score (" + (near.empty() ? std::string() : "did you mean " + near + "? ") +
                            "docs/reference.md lists them)");
      }
      if (is_convergence_metric(metric) && !localizes) of.fail(metric, "applies to localizing estimates only: give --localizes");
      YamlMap range = of.map(metric);
      ScoreBound b;
      b.estimate = name, b.metric = metric, b.where = position_of(range.node(), r->path);
      read_min_max(range, kAnyNumber, "a bound", &b.min, &b.max);
      range.finish();
      r->bounds.per_run.push_back(b);
    }
  }
}

// The sweep's own reader, over the estimates as a scenario's estimators.
void read_sweep_bounds(YAML::Node block, BoundsReading* r) {
  EstimationSetup setup;
  setup.source_file = r->path;
  for (const ScoredEstimate& e : r->estimates) {
    EstimatorConfig config;
    config.name = e.name;
    config.type = recorded_type(e.has_covariance);
    config.localizes = e.localizes;
    setup.estimators.push_back(config);
  }
  for (const ScoreBound& b : r->bounds.per_run) setup.expectations.push_back({b.estimate, b.metric, b.min, b.max, b.where});
  if (r->scenario && block.IsMap()) {
    // The claims on estimates scored (and `seeds`), the nodes themselves: their positions are kept.
    YAML::Node kept(YAML::NodeType::Map);
    for (const auto& entry : block) {
      const std::string name = entry.first.Scalar();
      if (name == "seeds" || r->scored(name)) {
        kept[entry.first] = entry.second;
      } else {
        r->left_out(name, "expect_sweep");
      }
    }
    block = kept;
  }
  read_sweep_expectations(YamlMap(block, r->path, "expect_sweep"), &setup);
  r->bounds.sweep = setup.sweep_expectations;
}

}  // namespace

ScoreBounds read_score_bounds(const std::string& path, const std::vector<ScoredEstimate>& estimates, bool sweep) {
  const YAML::Node yaml = load_yaml_file(path);
  YamlMap root(yaml, path, "");
  BoundsReading r{path, estimates, {}, false, {}};
  for (const ScoredEstimate& e : estimates) r.names.push_back(e.name);
  // A scenario (or a replay config) as the bounds file: its blocks, on the
  // estimates it shares with those scored; its other keys are its own.
  r.scenario = root.has("estimators");
  if (root.has("expect")) read_run_bounds(root.map("expect"), &r);
  if (root.has("expect_sweep") && sweep) {
    read_sweep_bounds(root.value("expect_sweep"), &r);
  } else if (root.has("expect_sweep") && r.scenario) {
    root.value("expect_sweep");  // a single run's score has no sweep to judge
    r.bounds.notes.push_back("expect_sweep of " + path + " left out: no sweep is scored");
  } else if (root.has("expect_sweep")) {
    root.fail("expect_sweep", "bounds a sweep's statistics: score a sweep folder to use it");
  }
  if (!r.scenario) root.finish();
  return r.bounds;
}

std::string ScoreBoundOutcome::describe() const {
  char value_text[32];
  std::snprintf(value_text, sizeof value_text, "%.6g", value);
  return std::string(held ? "held:  " : "MISSED:") + " " + bound.estimate + "." + bound.metric + " = " + value_text + ", expected " +
         bound.range_text() + " (" + format_position(bound.where) + ")";
}

std::vector<ScoreBoundOutcome> judge_score_bounds(const std::vector<ScoreBound>& bounds, const std::vector<std::string>& names,
                                                  const std::vector<TrajectoryScore>& scores) {
  std::vector<ScoreBoundOutcome> outcomes;
  for (const ScoreBound& b : bounds) {
    const auto at = std::find(names.begin(), names.end(), b.estimate);
    ScoreBoundOutcome o{b, std::nan(""), false};
    if (at != names.end()) {
      for (const auto& [name, v] : score_values(scores[static_cast<std::size_t>(at - names.begin())])) {
        if (name == b.metric) o.value = v;
      }
    }
    o.held = std::isfinite(o.value) && (!b.min || o.value >= *b.min) && (!b.max || o.value <= *b.max);
    outcomes.push_back(o);
  }
  return outcomes;
}

}  // namespace driftlab
