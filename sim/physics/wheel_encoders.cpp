// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/wheel_encoders.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace driftlab {

WheelEncoders::WheelEncoders(double ticks_per_wheel_rev, double nominal_wheel_radius_m,
                             const EncoderNoise& noise, RandomStream random)
    : ticks_per_rad_(ticks_per_wheel_rev / (2.0 * M_PI)),
      // var(ticks) = k·|Δφ·r| · (ticks per metre)² = k·r·(ticks/rad)²/r² per radian.
      noise_ticks2_per_rad_(noise.wheel_noise_m2_per_m * ticks_per_rad_ * ticks_per_rad_ /
                            nominal_wheel_radius_m),
      random_(std::move(random)) {}

EncoderReading WheelEncoders::sample(double t_s, double left_angle_rad, double right_angle_rad) {
  const double angles[2] = {left_angle_rad, right_angle_rad};
  std::int64_t ticks[2];
  for (int i = 0; i < 2; ++i) {
    const double delta_rad = angles[i] - last_angle_rad_[i];
    last_angle_rad_[i] = angles[i];
    count_[i] += delta_rad * ticks_per_rad_;
    if (noise_ticks2_per_rad_ > 0.0 && delta_rad != 0.0) {
      count_[i] += random_.normal(0.0, std::sqrt(noise_ticks2_per_rad_ * std::abs(delta_rad)));
    }
    // Past 2^52 a double no longer counts single ticks (and past 2^63 the
    // cast wraps): refused, not wrapped or frozen; a NaN wheel angle (the
    // physics diverged) fails here too.
    constexpr double kMostExactCount = 4503599627370496.0;  // 2^52
    if (!(std::abs(count_[i]) <= kMostExactCount)) {
      throw std::runtime_error("the " + std::string(i == 0 ? "left" : "right") + " wheel's encoder count is " +
                               std::to_string(count_[i]) + " ticks at t = " + std::to_string(t_s) +
                               " s, past the 2^52 a tick count holds exactly (fewer ticks a wheel turn, less "
                               "noise or a shorter run)");
    }
    ticks[i] = static_cast<std::int64_t>(std::floor(count_[i]));
  }
  return {t_s, ticks[0], ticks[1]};
}

}  // namespace driftlab
