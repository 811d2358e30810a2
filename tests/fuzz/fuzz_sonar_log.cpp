// SPDX-License-Identifier: Apache-2.0
// Fuzzes the sonar log reader against the Pioneer's ring of 16 sonars.
#include "sim/run/scenario.h"
#include "sim/logs/sonar_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  static const Scenario scenario = load_scenario(DRIFTLAB_SOURCE_DIR "/scenarios/office_global.yaml");
  const std::string path = fuzz::write_input("logs/sonar.csv", data, size);
  fuzz::expect_accept_or_config_error(path, [&] { read_sonar_log(path, scenario); });
  return 0;
}
