// SPDX-License-Identifier: Apache-2.0
// `driftlab bench`'s fixed costs: what a command costs before and after its
// work, each this executable started afresh (as a user or a sweep's worker
// is): the process alone (`--version`: the loader and every library it
// maps, OSMesa's LLVM among them, and the command table), a run of a tenth
// of a second of quickstart without its snapshot, a replay of a second's
// log, and a one-run sweep on one worker (its plan, its worker process, its
// folder). A short run's wall time is mostly these.
#pragma once

namespace driftlab {

void print_fixed_cost_bench(int repeats);

}  // namespace driftlab
