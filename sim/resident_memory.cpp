#include "sim/resident_memory.h"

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

}  // namespace driftlab
