// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace driftlab {

// The cores this process may run on: its CPU affinity (taskset, cgroups'
// cpusets, a batch scheduler's allocation), not the machine's count. At least 1.
int available_cores();

}  // namespace driftlab
