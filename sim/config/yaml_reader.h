// SPDX-License-Identifier: Apache-2.0
// Typed, validated reading of YAML maps with file positions in every error.
// Loaders read each key through a YamlMap, then call finish(), which rejects
// unknown keys; no string-keyed map travels past a loader.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sim/config/config_error.h"

namespace driftlab {

// Refuses (ConfigError) a config file over 10 MB before it is read.
void check_config_file_size(const std::string& path);

// Refuses (ConfigError) a path that does not exist, is a folder, or is a
// FIFO, a socket or a device: an input file must be a regular file, checked
// by its type before it is opened (a FIFO would block the open, a device
// would never end).
void check_input_file(const std::string& path);

// A config file's text, read once: a missing file, a folder, a FIFO or a
// device (refused before it is read) and a file over 10 MB become ConfigError.
std::string read_config_text(const std::string& path);
// Parses a config's text (read from `path`); syntax errors become ConfigError.
YAML::Node parse_yaml_text(const std::string& text, const std::string& path);
// Both.
YAML::Node load_yaml_file(const std::string& path);

// Paths inside a config are relative to the config file.
std::string resolve_config_path(const std::string& config_path, const std::string& relative);

SourcePosition position_of(const YAML::Node& node, const std::string& file);

// Accepted range of a number; numbers must also be finite.
struct NumberRule {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};
inline const NumberRule kAnyNumber{};
inline const NumberRule kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline const NumberRule kNonNegative{0.0, std::numeric_limits<double>::infinity(), false};

class YamlMap {
 public:
  // `field_path` names this map in messages (e.g. "walls[2]"); empty at top level.
  YamlMap(YAML::Node node, std::string file, std::string field_path);

  bool has(const std::string& key) const;
  // The raw value of a key (marks it read); throws when the key is missing.
  YAML::Node value(const std::string& key);

  double number(const std::string& key, double default_value, const NumberRule& rule = kAnyNumber);
  double required_number(const std::string& key, const NumberRule& rule = kAnyNumber);
  // An integer in [min_value, max_value], read as such: never a wrap into a narrower type.
  std::int64_t integer(const std::string& key, std::int64_t default_value, std::int64_t min_value,
                       std::int64_t max_value);
  bool boolean(const std::string& key, bool default_value);
  std::string string(const std::string& key, const std::string& default_value);
  std::string required_string(const std::string& key);
  std::array<double, 2> required_vec2(const std::string& key, const NumberRule& rule = kAnyNumber);
  std::array<double, 3> required_vec3(const std::string& key, const NumberRule& rule = kAnyNumber);
  YamlMap map(const std::string& key);
  // Elements of a sequence-valued key; empty when the key is absent.
  std::vector<YAML::Node> sequence(const std::string& key);
  // Keys of this map in file order, each marked read.
  std::vector<std::string> keys();

  // Rejects keys that were never read, naming the nearest key this map was
  // asked for ("did you mean duration_s?").
  void finish() const;

  // Builds an error positioned at a key's value (or at this map if absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  std::string field(const std::string& key) const;
  const std::string& path() const { return field_path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

 private:
  double to_number(const YAML::Node& value, const std::string& key, const NumberRule& rule) const;
  std::vector<double> required_numbers(const std::string& key, std::size_t count, const NumberRule& rule);

  YAML::Node node_;
  std::string file_;
  std::string field_path_;
  // The keys not yet read that lie near `key`: a required key that is
  // missing is most often one of these, mistyped.
  std::string unread_near(const std::string& key) const;

  std::set<std::string> read_keys_;
  // Every key this map was asked about (read or tested with has()): the keys
  // it knows, for suggestions.
  mutable std::set<std::string> asked_keys_;
};

// The names of `names` as a message lists them: "'a', 'b' or 'c'".
std::string one_of_text(const std::vector<std::string>& names);

// A key whose value is one of a closed set of names, read as the value it
// names (an enum, mostly); absent, `default_value`. Any other string is an
// error at the key: "must be 'a', 'b' or 'c', got 'x'".
template <typename Value>
Value choice(YamlMap& map, const std::string& key, Value default_value,
             std::initializer_list<std::pair<const char*, Value>> options) {
  if (!map.has(key)) {
    map.string(key, "");  // marks it read
    return default_value;
  }
  const std::string found = map.string(key, "");
  std::vector<std::string> names;
  for (const auto& [name, value] : options) {
    if (found == name) return value;
    names.emplace_back(name);
  }
  map.fail(key, "must be " + one_of_text(names) + ", got '" + found + "'");
}

// The same for a key that must be given.
template <typename Value>
Value required_choice(YamlMap& map, const std::string& key, std::initializer_list<std::pair<const char*, Value>> options) {
  map.value(key);  // throws when it is missing
  return choice(map, key, options.begin()->second, options);
}

}  // namespace driftlab
