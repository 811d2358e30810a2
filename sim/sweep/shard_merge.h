// SPDX-License-Identifier: Apache-2.0
// The shards of a sweep (`driftlab sweep --shard K/N`, each its own folder)
// joined back into the sweep they are slices of: checked to be shards of the
// same sweep, each once, all of them, each holding exactly its runs, and the
// scenario unchanged since they ran.
#pragma once

#include <string>
#include <vector>

#include "sim/run/scenario.h"
#include "sim/sweep/sweep_plan.h"
#include "sim/sweep/sweep_record.h"

namespace driftlab {

struct MergedSweep {
  SweepPlan plan;                    // the unsharded sweep's
  std::vector<Scenario> combinations;  // one scenario per grid combination
  std::vector<RunRecord> records;    // every run, in run order
};

// Reads and joins the shard folders; throws ConfigError naming the shard's
// file and what is wrong.
MergedSweep merge_shards(const std::vector<std::string>& shard_dirs);

}  // namespace driftlab
