// SPDX-License-Identifier: Apache-2.0
// Fuzzes a map_server map's image (PGM, PPM or PNG), read into an occupancy
// grid with map_server's default thresholds and made into walls and unknown
// regions, as a world that is a map_server map is.
#include "sim/model/map_image.h"
#include "sim/model/map_server_map.h"
#include "sim/model/world_description.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("map_fuzz.img", data, size);
  fuzz::expect_accept_or_config_error(path, [&] {
    const PixelImage image = read_map_image(path);
    const OccupancyGrid grid = map_server_grid(MapServerSettings{}, image);
    grid_world(grid, 0.5, {path, 0, 0});
  });
  return 0;
}
