// SPDX-License-Identifier: Apache-2.0
// Fuzzes the ground-truth log reader (TUM and plain), then interpolates an
// accepted truth where replay does: at, between and beyond its stamps.
#include <cmath>

#include "sim/logs/truth_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace driftlab;
  const std::string path = fuzz::write_input("logs/truth.csv", data, size);
  for (const TruthLogFormat format : {TruthLogFormat::kTum, TruthLogFormat::kPlain}) {
    fuzz::expect_accept_or_config_error(path, [&] {
      const TruthLog log = read_truth_log(path, format);
      Pose2 pose;
      for (std::size_t i = 0; i < log.poses.size(); ++i) {
        const double t = log.poses[i].t_s;
        for (const double at : {t, std::nextafter(t, -INFINITY), t + 0.5e-3}) {
          if (interpolate_truth(log.poses, at, 1.0, &pose) && !(std::isfinite(pose.x_m) && std::isfinite(pose.theta_rad))) {
            fuzz::abort_on_unexpected(path, "interpolated a pose that is not finite");
          }
        }
      }
    });
  }
  return 0;
}
