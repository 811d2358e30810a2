// The process's resident set size, for soak runs' memory bound.
#pragma once

namespace driftlab {

// In MiB, from /proc/self/statm; NaN where that cannot be read.
double resident_memory_mb();

}  // namespace driftlab
