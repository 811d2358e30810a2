// SPDX-License-Identifier: Apache-2.0
#include "sim/config/clock_ns.h"

#include <cmath>

namespace driftlab {

namespace {
constexpr std::int64_t kExactNs = std::int64_t{1} << 53;
constexpr std::int64_t kNsPerSecond = 1'000'000'000;
}  // namespace

double seconds_from_ns(std::int64_t ns) {
  if (ns > -kExactNs && ns < kExactNs) return static_cast<double>(ns) / 1e9;  // both exact: one rounding
  const std::int64_t s = ns / kNsPerSecond;
  return static_cast<double>(s) + static_cast<double>(ns - s * kNsPerSecond) / 1e9;
}

std::int64_t ns_from_seconds(double t_s) {
  const double whole = std::floor(t_s);
  // Split so that the fraction keeps its bits: whole seconds are exact in a double.
  return static_cast<std::int64_t>(whole) * kNsPerSecond + std::llround((t_s - whole) * 1e9);
}

}  // namespace driftlab
