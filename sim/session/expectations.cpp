// SPDX-License-Identifier: Apache-2.0
#include "sim/session/expectations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace driftlab {

std::string ExpectationOutcome::describe() const {
  std::ostringstream out;
  out << expectation.estimator << "." << expectation.metric << " = " << value << ", expected ";
  if (expectation.min) out << ">= " << *expectation.min;
  if (expectation.min && expectation.max) out << " and ";
  if (expectation.max) out << "<= " << *expectation.max;
  out << " (" << format_position(expectation.where) << ")";
  return out.str();
}

std::vector<ExpectationOutcome> check_expectations(const std::vector<Expectation>& expectations,
                                                   const RunResult& result) {
  std::vector<ExpectationOutcome> outcomes;
  for (const Expectation& expectation : expectations) {
    ExpectationOutcome outcome;
    outcome.expectation = expectation;
    outcome.value = std::nan("");
    if (expectation.estimator == kGoalsExpectationKey) {
      // The worst goal; NaN (a failure) when there are none or one was not reached.
      double worst = result.goals.empty() ? std::nan("") : 0.0;
      for (const GoalResult& goal : result.goals) {
        worst = std::max(worst, expectation.metric == "max_position_error_m" ? goal.position_error_m : goal.heading_error_rad);
        if (!goal.reached) worst = std::nan("");
      }
      outcome.value = worst;
    }
    for (const EstimateResult& estimate : result.estimates) {
      if (estimate.name != expectation.estimator) continue;
      for (const auto& [name, value] : estimate.metrics.named_values()) {
        if (name == expectation.metric) outcome.value = value;
      }
    }
    outcome.passed = std::isfinite(outcome.value) && (!expectation.min || outcome.value >= *expectation.min) &&
                     (!expectation.max || outcome.value <= *expectation.max);
    outcomes.push_back(outcome);
  }
  return outcomes;
}

bool run_passed(const RunResult& result, const std::vector<ExpectationOutcome>& outcomes) {
  bool passed = !result.robot_tipped && result.non_finite_records == 0 && (!result.memory_check || result.memory_check->passed);
  for (const auto& outcome : outcomes) passed = passed && outcome.passed;
  return passed;
}

std::string MemoryOutcome::describe() const {
  char text[320];
  if (!std::isfinite(base_mb)) {
    std::snprintf(text, sizeof text, "memory: no resident-memory sample at or after %g s, expected growth <= %+g%% (%s)",
                  after_s, 100.0 * max_growth, where.c_str());
  } else {
    std::snprintf(text, sizeof text, "memory: %.1f MB at %g s, at most %.1f MB after (%+.1f%%), expected <= %+g%% (%s)",
                  base_mb, after_s, peak_mb, 100.0 * growth, 100.0 * max_growth, where.c_str());
  }
  return text;
}

}  // namespace driftlab
