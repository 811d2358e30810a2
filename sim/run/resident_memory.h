// SPDX-License-Identifier: Apache-2.0
// The process's resident set size, sampled by soak runs, and judged against
// their memory bound (expect_memory).
#pragma once

#include <vector>

#include "sim/run/scenario.h"
#include "sim/session/run_result.h"

namespace driftlab {

// In MiB, from /proc/self/statm; NaN where that cannot be read.
double resident_memory_mb();

// Judges sampled resident memory against expect_memory: the growth from the
// first sample at or after after_s to the largest sample from then on. A run
// with no sample that late (it stopped early) fails.
MemoryOutcome check_memory(const MemoryExpectation& expectation, const std::vector<MemorySample>& memory);

}  // namespace driftlab
