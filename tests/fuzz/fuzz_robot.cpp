// SPDX-License-Identifier: Apache-2.0
// Fuzzes the robot loader: URDF through urdfdom, then driftlab's reading of
// the drive, wheels, casters and sonar ring from it.
#include "sim/model/robot_description.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("robots_fuzz.urdf", data, size);
  fuzz::expect_accept_or_config_error(path, [&] { load_robot(path); });
  return 0;
}
