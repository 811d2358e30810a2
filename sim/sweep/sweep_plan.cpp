// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/sweep_plan.h"

#include <cctype>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>

#include "sim/config/config_error.h"
#include "sim/config/shipped_data.h"

namespace driftlab {

namespace {

bool parse_unsigned(const std::string& text, std::uint64_t* value) {
  if (text.empty() || text.size() > 19) return false;
  for (const char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  *value = std::stoull(text);
  return true;
}

// Splits at commas outside brackets and braces.
std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> parts(1);
  int depth = 0;
  for (const char c : text) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

}  // namespace

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path, 0, 0}, "cannot open file");
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    hash = (hash ^ static_cast<unsigned char>(*it)) * 0x100000001b3ULL;
  }
  char text[24];
  std::snprintf(text, sizeof text, "%016" PRIx64, hash);
  return text;
}

void SweepPlan::set_scenario(const std::string& path_or_name) {
  scenario_file = argument_file(DataKind::kScenario, path_or_name);
  scenario_digest = file_digest(scenario_file);
}

std::vector<std::uint64_t> parse_seeds(const std::string& text, const std::string& flag) {
  const SourcePosition where{flag + " " + text, 0, 0};
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const std::string& part : split_top_level(text)) {
    const auto dots = part.find("..");
    std::uint64_t first = 0, last = 0;
    const bool ok = dots == std::string::npos
                        ? parse_unsigned(part, &first) && (last = first, true)
                        : parse_unsigned(part.substr(0, dots), &first) && parse_unsigned(part.substr(dots + 2), &last);
    if (!ok) throw ConfigError(where, "expected seeds like 1..200 or 1,5,9 (whole numbers >= 0), got '" + part + "'");
    if (last < first) throw ConfigError(where, "the range " + part + " runs backwards");
    if (last > static_cast<std::uint64_t>(INT64_MAX)) {
      throw ConfigError(where, "seeds are whole numbers from 0 to 9223372036854775807 (2^63 - 1), got '" + part + "'");
    }
    if (last - first >= kMostSweepRuns || seeds.size() + (last - first + 1) > kMostSweepRuns) {
      throw ConfigError(where, "more than " + std::to_string(kMostSweepRuns) + " seeds");
    }
    for (std::uint64_t seed = first;; ++seed) {
      if (!seen.insert(seed).second) throw ConfigError(where, "seed " + std::to_string(seed) + " is given twice");
      seeds.push_back(seed);
      if (seed == last) break;
    }
  }
  return seeds;
}

std::uint64_t parse_seed(const std::string& text, const std::string& flag) {
  std::uint64_t seed = 0;
  if (!parse_unsigned(text, &seed) || seed > static_cast<std::uint64_t>(INT64_MAX)) {
    throw ConfigError({flag + " " + text, 0, 0}, "must be a whole number from 0 to 9223372036854775807 (2^63 - 1)");
  }
  return seed;
}

GridAxis parse_grid_axis(const std::string& text, const std::string& flag) {
  const ScenarioOverride o = parse_override(text, flag);
  GridAxis axis{o.key, split_top_level(o.value)};
  if (axis.values.size() > kMostGridValues) {
    throw ConfigError({flag + " " + o.key + "=...", 0, 0}, "holds " + std::to_string(axis.values.size()) + " values; at most " +
                                                              std::to_string(kMostGridValues) + " an axis");
  }
  std::set<std::string> seen;
  for (const std::string& value : axis.values) {
    if (value.find_first_not_of(" \t") == std::string::npos) {
      throw ConfigError({flag + " " + text, 0, 0}, "an empty value in the list");
    }
    if (!seen.insert(value).second) throw ConfigError({flag + " " + text, 0, 0}, "the value '" + value + "' is given twice");
  }
  return axis;
}

std::pair<int, int> parse_shard(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  std::uint64_t k = 0, n = 0;
  if (slash == std::string::npos || !parse_unsigned(text.substr(0, slash), &k) ||
      !parse_unsigned(text.substr(slash + 1), &n) || k < 1 || n < 1 || k > n || n > 100000) {
    throw ConfigError({flag + " " + text, 0, 0}, "expected K/N with 1 <= K <= N <= 100000, e.g. 2/8");
  }
  return {static_cast<int>(k), static_cast<int>(n)};
}

std::size_t SweepPlan::combination_count() const {
  std::size_t count = 1;
  for (const GridAxis& axis : grid) {
    if (axis.values.size() != 0 && count > SIZE_MAX / axis.values.size()) return SIZE_MAX;
    count *= axis.values.size();
  }
  return count;
}

void SweepPlan::check_axes() const {
  // A key swept twice, or swept and set, would label runs with values they did not run.
  for (std::size_t i = 0; i < grid.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (grid[j].key == grid[i].key) {
        throw ConfigError({"--grid " + grid[i].key, 0, 0}, "this key is swept twice: give each axis once, all its values in one list");
      }
    }
    for (const ScenarioOverride& set : sets) {
      if (set.key == grid[i].key) {
        throw ConfigError({"--grid " + grid[i].key, 0, 0}, "this key is also given by --set " + set.describe() + ": give it one way");
      }
    }
  }
}

void SweepPlan::check_size() const {
  // Counted in long double: eight axes of 256 values overflow 64 bits.
  long double combinations = 1.0L;
  std::string axes;
  for (const GridAxis& axis : grid) {
    combinations *= static_cast<long double>(axis.values.size());
    axes += (axes.empty() ? "" : " x ") + std::to_string(axis.values.size());
  }
  char count[32];
  if (combinations > static_cast<long double>(kMostCombinations)) {
    std::snprintf(count, sizeof count, "%.4Lg", combinations);
    throw ConfigError({"--grid", 0, 0}, "the axes (" + axes + " values) make " + count + " combinations; at most " +
                                            std::to_string(kMostCombinations) + " a sweep");
  }
  const long double runs = combinations * static_cast<long double>(seeds.size());
  if (runs > static_cast<long double>(kMostSweepRuns)) {
    std::snprintf(count, sizeof count, "%.4Lg", runs);
    throw ConfigError({"--seeds " + seeds_text(), 0, 0},
                      std::to_string(seeds.size()) + " seeds x " + std::to_string(combination_count()) + " combinations make " +
                          count + " runs; at most " + std::to_string(kMostSweepRuns) + " a sweep");
  }
}

SweepRun SweepPlan::run(std::size_t index) const {
  return {index, index / seeds.size(), seeds[index % seeds.size()]};
}

std::vector<ScenarioOverride> SweepPlan::grid_values(std::size_t combination) const {
  std::vector<ScenarioOverride> values(grid.size());
  for (std::size_t axis = grid.size(); axis-- > 0;) {
    const std::size_t count = grid[axis].values.size();
    values[axis] = {grid[axis].key, grid[axis].values[combination % count], "--grid"};
    combination /= count;
  }
  return values;
}

std::vector<ScenarioOverride> SweepPlan::overrides(std::size_t combination) const {
  std::vector<ScenarioOverride> all = sets;
  for (const ScenarioOverride& o : grid_values(combination)) all.push_back(o);
  return all;
}

std::string SweepPlan::seeds_text() const {
  std::string text;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    text += (text.empty() ? "" : ",") + std::to_string(seeds[i]);
    if (j > i) text += ".." + std::to_string(seeds[j]);
    i = j + 1;
  }
  return text;
}

bool SweepPlan::same_sweep(const SweepPlan& other) const {
  if (scenario_file != other.scenario_file || scenario_digest != other.scenario_digest || seeds != other.seeds || sets.size() != other.sets.size() ||
      grid.size() != other.grid.size() || shard_count != other.shard_count || bags != other.bags ||
      bag_ending != other.bag_ending) {
    return false;
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (sets[i].key != other.sets[i].key || sets[i].value != other.sets[i].value) return false;
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid[i].key != other.grid[i].key || grid[i].values != other.grid[i].values) return false;
  }
  return true;
}

}  // namespace driftlab
