// SPDX-License-Identifier: Apache-2.0
// Fuzzes the reader of the notes' calibration measurements (§1.4.6), then
// calibrates from what it accepts, as `driftlab calibrate` does.
#include <cmath>

#include "estimators/calibration.h"
#include "sim/logs/calibration_pairs.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("measurements/pairs.txt", data, size);
  fuzz::expect_accept_or_config_error(path, [&] {
    const std::vector<CalibrationPair> pairs = read_calibration_pairs(path);
    for (const CalibrationPair& pair : pairs) {
      if (!std::isfinite(pair.encoder) || !std::isfinite(pair.measured) || pair.encoder == 0.0) {
        fuzz::abort_on_unexpected(path, "accepted a pair that is not finite or has a zero encoder value");
      }
    }
    calibrate(pairs, 1.0);
  });
  return 0;
}
