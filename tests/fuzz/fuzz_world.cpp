// SPDX-License-Identifier: Apache-2.0
// Fuzzes the world loader (worlds/*.yaml: surfaces, walls, boxes, artifacts)
// and the 2-D map built from an accepted world, which every mcl run builds.
#include "sim/model/world_description.h"
#include "sim/model/world_map.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("worlds_fuzz.yaml", data, size);
  fuzz::expect_accept_or_config_error(path, [&] { build_map(load_world(path)); });
  return 0;
}
