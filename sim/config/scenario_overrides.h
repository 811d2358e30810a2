// SPDX-License-Identifier: Apache-2.0
// `--set key=value` (and each value of a `--grid`): one key of a scenario file
// replaced or added before the scenario is validated, so an override meets
// exactly the checks the file's own value would.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace driftlab {

struct ScenarioOverride {
  // Dotted path into the scenario's YAML: maps by key, lists by index
  // (`estimators.mcl.count`, `commands.0.move`, `sonar.range_sigma_m`).
  std::string key;
  // YAML text of the new value: `0.1`, `true`, `[1, 2]`, `{x: 1, y: 2}`;
  // `null` (or `~`) removes the key, so that its default applies.
  std::string value;

  // Where it came from on the command line, for messages: "--set" or "--grid".
  const char* flag = "--set";

  std::string describe() const { return key + "=" + value; }  // as typed after --set
  std::string origin() const { return std::string(flag) + " " + describe(); }  // "--grid duration_s=abc"
};

// Parses "key=value"; throws ConfigError naming `flag` (and the text) when there
// is no '=', the key is empty or has an empty part, or the key is `seed` (seeds
// are the sweep's own axis, given by --seed or --seeds).
ScenarioOverride parse_override(const std::string& text, const std::string& flag);

// Applies the overrides in order to a scenario's root map; a null value
// removes its key (a key that is not there, or a list's entry, is an error). The new nodes carry
// no file position, which is how load_scenario tells an override's bad value
// from the file's. Throws ConfigError (file `file`) when a path runs through a
// value or past the end of a list, or a value is not YAML.
void apply_overrides(YAML::Node root, const std::vector<ScenarioOverride>& overrides, const std::string& file);

}  // namespace driftlab
