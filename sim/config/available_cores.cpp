// SPDX-License-Identifier: Apache-2.0
#include "sim/config/available_cores.h"

#include <algorithm>
#include <thread>

#include <sched.h>

namespace driftlab {

int available_cores() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof allowed, &allowed) == 0) return std::max(1, CPU_COUNT(&allowed));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace driftlab
