// SPDX-License-Identifier: Apache-2.0
#include "sim/sweep/shard_merge.h"

#include <set>

#include "sim/config/config_error.h"
#include "sim/sweep/sweep_folder.h"
#include "sim/sweep/sweep_scenarios.h"

namespace driftlab {

MergedSweep merge_shards(const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw ConfigError({"driftlab merge", 0, 0}, "needs at least one shard folder");
  std::vector<SweepFolderContents> shards;
  for (const std::string& dir : shard_dirs) shards.push_back(read_sweep_folder(dir));
  const SweepPlan& first = shards.front().plan;
  std::set<int> seen;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SweepPlan& p = shards[i].plan;
    if (!p.same_sweep(first)) {
      throw ConfigError({shard_dirs[i] + "/sweep.json", 0, 0}, "is not a shard of the same sweep as " + shard_dirs[0] +
                                                                   " (scenario, its digest, seeds, --set, --grid and N must agree)");
    }
    if (!seen.insert(p.shard_index).second) {
      throw ConfigError({shard_dirs[i] + "/sweep.json", 0, 0}, "shard " + std::to_string(p.shard_index) + " is given twice");
    }
  }
  std::string missing;
  for (int k = 1; k <= first.shard_count; ++k) {
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!missing.empty()) {
    throw ConfigError({shard_dirs[0] + "/sweep.json", 0, 0},
                      "shard(s) " + missing + " of " + std::to_string(first.shard_count) + " missing");
  }
  MergedSweep merged;
  merged.plan = first;
  merged.plan.shard_index = merged.plan.shard_count = 1;
  const SweepPlan& plan = merged.plan;
  if (file_digest(plan.scenario_file) != plan.scenario_digest) {
    throw ConfigError({plan.scenario_file, 0, 0}, "has changed since the shards ran (its digest differs)");
  }
  merged.combinations = load_combinations(plan);
  // Each shard holds exactly its runs (read_sweep_folder checked membership
  // and order), so complete shards fill every run once.
  merged.records.resize(plan.run_count());
  for (std::size_t i = 0; i < shards.size(); ++i) {
    std::size_t expected = 0;
    for (std::size_t run = 0; run < plan.run_count(); ++run) expected += shards[i].plan.in_shard(run);
    if (shards[i].records.size() != expected) {
      throw ConfigError({shard_dirs[i] + "/sweep.csv", 0, 0}, "holds " + std::to_string(shards[i].records.size()) +
                                                                  " runs; its shard has " + std::to_string(expected));
    }
    for (const RunRecord& r : shards[i].records) merged.records[r.run.index] = r;
  }
  return merged;
}

}  // namespace driftlab
