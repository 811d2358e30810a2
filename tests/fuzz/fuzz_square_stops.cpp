// SPDX-License-Identifier: Apache-2.0
// Fuzzes the reader of UMBmark's measured stop positions: every stop it
// accepts is finite, as the test's arithmetic needs.
#include <cmath>

#include "estimators/umbmark.h"
#include "sim/logs/square_stops.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("measurements/stops.txt", data, size);
  fuzz::expect_accept_or_config_error(path, [&] {
    for (const SquareRunEnd& stop : read_square_stops(path)) {
      if (!std::isfinite(stop.x_m) || !std::isfinite(stop.y_m)) fuzz::abort_on_unexpected(path, "accepted a stop that is not finite");
    }
  });
  return 0;
}
