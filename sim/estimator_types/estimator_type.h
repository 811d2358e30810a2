// SPDX-License-Identifier: Apache-2.0
// An estimator type that a config's `estimators:` entry names with `type:`:
// how its settings are read from the entry, checked against the whole setup
// once it is read, and how an estimator is made from those settings and an
// EstimatorContext, the same context a plugin's factory gets. The built-in
// types, a plugin's (`type: plugin`) and a program's (`type: process`) are
// all types of one registry (estimator_types.h): there is one seam, and a new
// type is a file pair in this folder and a line in the registry.
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "estimators/estimator_context.h"
#include "estimators/pose_estimator.h"
#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/model/sonar_settings.h"
#include "sim/model/world_description.h"

namespace driftlab {

class EstimatorType;

// One entry of `estimators:` as read: its name, its type and that type's own
// settings (a DeadReckoningTypeSettings, an MclTypeSettings, ...).
struct EstimatorConfig {
  std::string name;      // the key under `estimators:`, used in outputs and `expect:`
  SourcePosition where;  // its entry, for what is found wrong only when it is built
  const EstimatorType* type = nullptr;
  bool localizes = false;  // its convergence is scored and reported (mcl, or `localizes: true`)
  std::any settings;       // the type's settings, as its reader returned them

  // The settings as the type's own struct; null when `type` keeps another.
  template <typename Settings>
  const Settings* settings_as() const { return std::any_cast<Settings>(&settings); }
  template <typename Settings>
  Settings* settings_as() { return std::any_cast<Settings>(&settings); }
};

// What a type's reader may know of the setup: what was read before `estimators:`.
struct EstimatorReading {
  const SonarSettings& sonar;  // the simulated (or logged) sonar: a filter's default beliefs
};

// What a type's check may know of the setup once it is read whole.
struct EstimatorSetupFacts {
  const YamlMap& root;            // the config's top level, for errors at its `estimators:` key
  const WorldDescription* world;  // null without a world (a replay may have none)
  bool sonar_runs = false;        // a `sonar:` block is enabled
  bool laser_runs = false;        // a `laser:` block is enabled
  std::function<EstimatorContext()> context;  // the context the estimator will be made with
};

// Memory that an estimator holds through a run, for the run's cost (run_cost.h).
struct HeldMemory {
  double bytes = 0.0;
  std::string why;  // "10000 samples (estimators.mcl.count)"
};

class EstimatorType {
 public:
  // Whether an entry's convergence is scored: never, always (a filter that
  // localizes), or as its `localizes:` key says (an estimator driftlab did not write).
  enum class Localizes { kNever, kAlways, kWhenSaid };

  std::string name;  // what `type:` names
  Localizes localizes = Localizes::kNever;
  bool has_covariance = true;  // false: no NEES to claim consistent (dead reckoning)
  bool needs_map = false;      // its context carries the map (built once a setup, when one needs it)

  // Reads the entry's keys, all but `type` and `localizes`, into config->settings.
  std::function<void(YamlMap& entry, const EstimatorReading& reading, EstimatorConfig* config)> read;
  // Checks the settings against the whole setup (the sensors a filter needs,
  // a map it fits over, a plugin's params); throws ConfigError. May be empty.
  std::function<void(const EstimatorConfig& config, const EstimatorSetupFacts& facts, YamlMap entry)> check;
  // Makes the estimator. May throw std::invalid_argument (a setting the
  // reader could not check, reported at the entry) or EstimatorFailure.
  std::function<std::unique_ptr<PoseEstimator>(const EstimatorContext& context, const EstimatorConfig& config)> make;
  // What it holds in memory through a run over `world`. May be empty: nothing worth counting.
  std::function<std::vector<HeldMemory>(const EstimatorConfig& config, const WorldDescription& world)> held_memory;
  // Sets threads that were left to the machine (0) to one: a sweep spreads its
  // runs over the cores already. May be empty: the type uses one thread.
  std::function<void(EstimatorConfig* config)> use_one_thread;
};

// An EstimatorType whose reader returns, and whose factory takes, `Settings`;
// its other hooks are set on the result (each finds the settings with
// config.settings_as<Settings>()).
template <typename Settings>
EstimatorType typed_estimator_type(std::string name, Settings (*read)(YamlMap& entry, const EstimatorReading& reading),
                                   std::unique_ptr<PoseEstimator> (*make)(const EstimatorContext& context,
                                                                          const Settings& settings)) {
  EstimatorType type;
  type.name = std::move(name);
  type.read = [read](YamlMap& entry, const EstimatorReading& reading, EstimatorConfig* config) {
    config->settings = read(entry, reading);
  };
  type.make = [make](const EstimatorContext& context, const EstimatorConfig& config) {
    return make(context, *config.settings_as<Settings>());
  };
  return type;
}

}  // namespace driftlab
