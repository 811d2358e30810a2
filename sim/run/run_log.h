// SPDX-License-Identifier: Apache-2.0
// The log of a simulated run, for `driftlab run --record`: what a real
// robot's log would hold (its encoder ticks, its sonar readings, and the truth
// a motion-capture system would give), with a replay config that runs it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/config/scenario_overrides.h"
#include "sim/run/scenario.h"
#include "sim/session/run_result.h"

namespace driftlab {

// The log of a simulated run for `driftlab run --record`: files (paths inside
// the run folder) log/encoders.txt, log/sonar.txt, log/truth.txt (at every
// encoder sample, so the record times' poses are in it exactly) and
// replay.yaml, whose replay gives the run's estimates and hash bit for bit.
// `run_folder` is where the folder will be (for the paths in replay.yaml);
// `overrides` are the run's --set, whose values replay.yaml carries too.
std::vector<std::pair<std::string, std::string>> record_run_log(const Scenario& scenario, const RunResult& result,
                                                                const std::vector<ScenarioOverride>& overrides,
                                                                const std::string& run_folder);

// replay_bag.yaml for `driftlab run --bag`: the same config reading the bag
// at `bag_path` (sim/logs/run_bag_messages.h says what it holds): the wheel
// angles for ticks, the sonar readings with their kinds, and the truth from tf.
std::string bag_replay_config(const Scenario& scenario, const RunResult& result,
                              const std::vector<ScenarioOverride>& overrides, const std::string& run_folder,
                              const std::string& bag_path);

}  // namespace driftlab
