// SPDX-License-Identifier: Apache-2.0
// `driftlab bench`'s bags against text: fit_drive's 21 minutes recorded once
// as text logs and as each bag `run --bag` writes (ROS 1, MCAP, rosbag2
// SQLite), then `driftlab replay` and `driftlab fit` of each, interleaved,
// as a user runs them (this executable, started afresh each time).
#pragma once

namespace driftlab {

void print_bag_bench(int repeats);

}  // namespace driftlab
