// SPDX-License-Identifier: Apache-2.0
// What a sweep runs: one scenario, a list of seeds, fixed overrides (--set)
// and a grid of overrides (--grid), every grid combination with every seed,
// optionally cut into the K-th of N deterministic slices (--shard K/N).
//
// Runs are numbered combination-major: run = combination·seeds + seed index,
// the grid's last axis varying fastest. A shard takes every N-th run
// (run mod N = K − 1), so each shard gets a like mix of combinations.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/config/scenario_overrides.h"

namespace driftlab {

constexpr std::size_t kMostSweepRuns = 1000000;
constexpr std::size_t kMostCombinations = 10000;
constexpr std::size_t kMostGridValues = 1000;  // a --grid axis's

struct GridAxis {
  std::string key;                  // as in --set
  std::vector<std::string> values;  // YAML texts, in the order given
};

struct SweepRun {
  std::size_t index = 0;        // in the whole sweep
  std::size_t combination = 0;  // which grid point
  std::uint64_t seed = 0;
};

struct SweepPlan {
  std::string scenario_file;
  std::string scenario_digest;  // FNV-1a of the scenario file's bytes: shards must share it
  std::vector<std::uint64_t> seeds;  // distinct, in the order given
  std::vector<ScenarioOverride> sets;
  std::vector<GridAxis> grid;
  bool bags = false;    // --bag: each run also written as a bag, into the folder's bags/
  std::string bag_ending = ".bag";  // --bag-format: ".bag" (ROS 1) or ".mcap" (ROS 2)
  int shard_index = 1;  // 1-based K of --shard K/N
  int shard_count = 1;

  // Saturates at SIZE_MAX rather than wrapping; check_size() bounds it.
  std::size_t combination_count() const;
  std::size_t run_count() const { return combination_count() * seeds.size(); }
  SweepRun run(std::size_t index) const;
  bool in_shard(std::size_t run_index) const {
    return run_index % static_cast<std::size_t>(shard_count) == static_cast<std::size_t>(shard_index - 1);
  }
  // The grid values of a combination, one per axis.
  std::vector<ScenarioOverride> grid_values(std::size_t combination) const;
  // The --set overrides, then the combination's grid values.
  std::vector<ScenarioOverride> overrides(std::size_t combination) const;
  // "1..20,40": the seeds as parse_seeds reads them back.
  std::string seeds_text() const;
  // Throws ConfigError for a key swept twice, or swept and set by --set.
  void check_axes() const;
  // At most kMostCombinations grid points (each is loaded and checked before
  // the first run) and kMostSweepRuns runs; throws ConfigError naming --grid or --seeds.
  void check_size() const;
  // The same sweep, shards aside: what merge requires of its inputs.
  bool same_sweep(const SweepPlan& other) const;
  // scenario_file and scenario_digest from a command line's scenario: a
  // file, or a shipped scenario's name (sim/config/shipped_data.h).
  void set_scenario(const std::string& path_or_name);
};

// FNV-1a (64 bits) of a file's bytes as 16 hex digits; throws ConfigError when unreadable.
std::string file_digest(const std::string& path);

// "1..200", "3,5,8", "1..10,100..110"; ascending ranges of seeds 0 to 2^63 - 1, no seed
// twice, at most 1,000,000 in all. Throws ConfigError naming `flag`.
std::vector<std::uint64_t> parse_seeds(const std::string& text, const std::string& flag);
// One seed, 0 to 2^63 - 1 (a scenario's seed is signed in YAML): digits
// only, checked before conversion, so 2^63 is refused, not clamped or wrapped.
std::uint64_t parse_seed(const std::string& text, const std::string& flag);
// "key=v1,v2,..."; commas inside [] or {} belong to a value; at most
// kMostGridValues values. Throws ConfigError.
GridAxis parse_grid_axis(const std::string& text, const std::string& flag);
// "K/N" with 1 ≤ K ≤ N. Throws ConfigError.
std::pair<int, int> parse_shard(const std::string& text, const std::string& flag);

}  // namespace driftlab
