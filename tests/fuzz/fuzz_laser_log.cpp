// SPDX-License-Identifier: Apache-2.0
// Fuzzes the laser log reader against the Pioneer's 181-beam laser.
#include "sim/logs/laser_log.h"
#include "sim/run/scenario.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  static const Scenario scenario = load_scenario(DRIFTLAB_SOURCE_DIR "/scenarios/office_global_laser.yaml");
  const std::string path = fuzz::write_input("logs/laser.txt", data, size);
  fuzz::expect_accept_or_config_error(path, [&] { read_laser_log(path, scenario); });
  return 0;
}
