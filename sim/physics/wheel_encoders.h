// SPDX-License-Identifier: Apache-2.0
// The robot's wheel encoders (§1.3.2): integer tick counts sampled from the
// true wheel angles every encoder period. Each sample's increment of rolled
// distance gets random noise of variance k·|increment| before quantization, the
// per-wheel form of the notes' range error (Eq 1-8), so odometry error grows
// with distance, not time. Counts never wrap (64-bit).
#pragma once

#include <cstdint>

#include "estimators/encoder_reading.h"
#include "estimators/random_stream.h"

namespace driftlab {

struct EncoderNoise {
  // Variance of a wheel's reported rolled distance per metre rolled (m²/m).
  double wheel_noise_m2_per_m = 0.0;
};

class WheelEncoders {
 public:
  // `ticks_per_wheel_rev` from the drive train; `nominal_wheel_radius_m`
  // converts the noise from metres to ticks.
  WheelEncoders(double ticks_per_wheel_rev, double nominal_wheel_radius_m, const EncoderNoise& noise,
                RandomStream random);

  // A reading at time t from the wheels' cumulative angles (forward positive).
  EncoderReading sample(double t_s, double left_angle_rad, double right_angle_rad);

 private:
  double ticks_per_rad_;
  double noise_ticks2_per_rad_;  // noise variance in ticks² per radian turned
  RandomStream random_;
  double last_angle_rad_[2] = {0.0, 0.0};
  double count_[2] = {0.0, 0.0};  // continuous count before quantization
};

}  // namespace driftlab
