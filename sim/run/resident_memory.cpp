// SPDX-License-Identifier: Apache-2.0
#include "sim/run/resident_memory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <unistd.h>

namespace driftlab {

double resident_memory_mb() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return std::nan("");
  long total_pages = 0, resident_pages = 0;
  const int read = std::fscanf(statm, "%ld %ld", &total_pages, &resident_pages);
  std::fclose(statm);
  if (read != 2) return std::nan("");
  return static_cast<double>(resident_pages) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

MemoryOutcome check_memory(const MemoryExpectation& expectation, const std::vector<MemorySample>& memory) {
  MemoryOutcome outcome;
  outcome.max_growth = expectation.max_growth;
  outcome.after_s = expectation.after_s;
  outcome.where = format_position(expectation.where);
  outcome.base_mb = outcome.peak_mb = outcome.growth = std::nan("");
  for (const MemorySample& sample : memory) {
    if (sample.t_s < expectation.after_s) continue;
    if (std::isnan(outcome.base_mb)) outcome.base_mb = outcome.peak_mb = sample.resident_mb;
    outcome.peak_mb = std::max(outcome.peak_mb, sample.resident_mb);
  }
  outcome.growth = outcome.peak_mb / outcome.base_mb - 1.0;
  outcome.passed = std::isfinite(outcome.growth) && outcome.growth <= expectation.max_growth;
  return outcome;
}

}  // namespace driftlab
