// SPDX-License-Identifier: Apache-2.0
// Time stamps in whole nanoseconds, as ROS keeps them (a second and a
// nanosecond count). The simulated clock is kept on this grid, so a run's
// stamps survive a bag bit for bit: a stamp is the double nearest its whole
// nanosecond count, the value seconds_from_ns gives.
#pragma once

#include <cstdint>

namespace driftlab {

// Whole nanoseconds within a double's integers (±2^53 ns, about 104 days) are
// divided exactly rounded; beyond them (epoch stamps), seconds and nanoseconds
// are added, good to a double's precision there.
double seconds_from_ns(std::int64_t ns);
// The nearest whole nanosecond; |t_s| must lie within ±9.2e9 s.
std::int64_t ns_from_seconds(double t_s);

}  // namespace driftlab
