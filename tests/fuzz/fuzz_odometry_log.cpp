// SPDX-License-Identifier: Apache-2.0
// Fuzzes the odometry log reader in each of its formats (ticks, increments,
// velocities, poses) on the same text, with the default gap rule and a tight one.
#include "sim/logs/odometry_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("logs/encoders.csv", data, size);
  for (const OdometryLogFormat format :
       {OdometryLogFormat::kTicks, OdometryLogFormat::kIncrements, OdometryLogFormat::kVelocities, OdometryLogFormat::kPoses}) {
    for (const double max_gap_s : {1.0, 0.015}) {
      fuzz::expect_accept_or_config_error(path, [&] { read_odometry_log(path, {format, max_gap_s}); });
    }
  }
  return 0;
}
