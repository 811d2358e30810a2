// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_scenarios.h"

#include <string>

#include "sim/config/config_error.h"

namespace driftlab {

std::vector<Scenario> load_combinations(const SweepPlan& plan) {
  std::vector<Scenario> combinations;
  for (std::size_t c = 0; c < plan.combination_count(); ++c) {
    combinations.push_back(load_scenario(plan.scenario_file, {}, plan.overrides(c)));
    const auto& first = combinations.front().estimators;
    const auto& these = combinations.back().estimators;
    bool same = first.size() == these.size();
    for (std::size_t e = 0; same && e < first.size(); ++e) same = first[e].name == these[e].name;
    if (!same) {
      throw ConfigError({plan.scenario_file, 0, 0}, "every grid combination must have the same estimators; combination " +
                                                        std::to_string(c) + " has others");
    }
  }
  return combinations;
}

}  // namespace driftlab
