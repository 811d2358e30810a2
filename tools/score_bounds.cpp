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

bool is_convergence_metric(const std::string& metric) {
  return metric == "converged" || metric == "convergence_time_s" || metric == "ate_after_convergence_m";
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

ScoreBounds read_score_bounds(const std::string& path, const std::vector<ScoredEstimate>& estimates, bool sweep) {
  const YAML::Node yaml = load_yaml_file(path);
  YamlMap root(yaml, path, "");
  ScoreBounds bounds;
  std::vector<std::string> names;
  for (const ScoredEstimate& e : estimates) names.push_back(e.name);
  const std::vector<std::string> metrics = metric_names();
  // A scenario (or a replay config) as the bounds file: its blocks, on the
  // estimates it shares with those scored; its other keys are its own.
  const bool scenario = root.has("estimators");
  const auto left_out = [&](const std::string& name, const char* block) {
    bounds.notes.push_back(std::string(block) + "." + name + " of " + path + " left out: " +
                           (name == "goals" ? "a scenario's goals are not a trajectory's" : "no estimate is scored as " + name));
  };
  if (root.has("expect")) {
    YamlMap expect = root.map("expect");
    for (const std::string& name : expect.keys()) {
      const auto scored = std::find(names.begin(), names.end(), name);
      if (scenario && scored == names.end()) {
        left_out(name, "expect");
        continue;
      }
      if (scored == names.end()) {
        const std::string near = nearest_name(name, names);
        expect.fail(name, "is not one of the estimates scored" + (near.empty() ? std::string() : "; did you mean " + near + "?"));
      }
      YamlMap of = expect.map(name);
      for (const std::string& metric : of.keys()) {
        if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
          const std::string near = nearest_name(metric, metrics);
          of.fail(metric, "is not a metric of a score (" + (near.empty() ? std::string() : "did you mean " + near + "? ") +
                              "docs/reference.md lists them)");
        }
        if (is_convergence_metric(metric) && !estimates[static_cast<std::size_t>(scored - names.begin())].localizes) {
          of.fail(metric, "applies to localizing estimates only: give --localizes");
        }
        YamlMap range = of.map(metric);
        ScoreBound b;
        b.estimate = name, b.metric = metric, b.where = position_of(range.node(), path);
        read_min_max(range, kAnyNumber, "a bound", &b.min, &b.max);
        range.finish();
        bounds.per_run.push_back(b);
      }
    }
  }
  if (root.has("expect_sweep") && (sweep || !scenario)) {
    if (!sweep) root.fail("expect_sweep", "bounds a sweep's statistics: score a sweep folder to use it");
    // The sweep's own reader, over the estimates as a scenario's estimators.
    EstimationSetup setup;
    setup.source_file = path;
    for (const ScoredEstimate& e : estimates) {
      EstimatorConfig config;
      config.name = e.name;
      config.type = recorded_type(e.has_covariance);
      config.localizes = e.localizes;
      setup.estimators.push_back(config);
    }
    for (const ScoreBound& b : bounds.per_run) setup.expectations.push_back({b.estimate, b.metric, b.min, b.max, b.where});
    YAML::Node block = root.value("expect_sweep");
    if (scenario && block.IsMap()) {
      // The claims on estimates scored (and `seeds`), the nodes themselves: their positions are kept.
      YAML::Node kept(YAML::NodeType::Map);
      for (const auto& entry : block) {
        const std::string name = entry.first.Scalar();
        if (name == "seeds" || std::find(names.begin(), names.end(), name) != names.end()) {
          kept[entry.first] = entry.second;
        } else {
          left_out(name, "expect_sweep");
        }
      }
      block = kept;
    }
    read_sweep_expectations(YamlMap(block, path, "expect_sweep"), &setup);
    bounds.sweep = setup.sweep_expectations;
  } else if (scenario && root.has("expect_sweep")) {
    root.value("expect_sweep");  // a single run's score has no sweep to judge
    bounds.notes.push_back("expect_sweep of " + path + " left out: no sweep is scored");
  }
  if (!scenario) root.finish();
  return bounds;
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
