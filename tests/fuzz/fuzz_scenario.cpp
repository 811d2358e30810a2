// SPDX-License-Identifier: Apache-2.0
// Fuzzes the scenario loader, and the replay-config loader on the same text
// (a replay config is a scenario without the simulation): the input is a
// scenario file in scenarios/, next to the repository's robots/ and worlds/.
#include "sim/logs/log_replay.h"
#include "sim/run/scenario.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("scenarios/fuzz.yaml", data, size);
  fuzz::expect_accept_or_config_error(path, [&] { load_scenario(path); });
  fuzz::expect_accept_or_config_error(path, [&] { load_replay_config(path); });
  return 0;
}
