// SPDX-License-Identifier: Apache-2.0
// The nominal geometry of a differential-drive base: what an estimator believes
// about the robot's wheels. The simulated robot may differ (worn wheels, a
// wrong axle length); that difference is the systematic odometry error of §1.4.1.
#pragma once

#include <cstdint>
#include <string>

namespace driftlab {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.0975;       // Pioneer 3-DX: 195 mm wheels
  double wheel_separation_m = 0.334;    // d of Eq 1.1: distance between wheel contact lines
  double ticks_per_wheel_rev = 76600.0; // encoder counts per wheel revolution, after gearing
  // A calibration of each wheel's distance per tick (UMBmark's c_L and c_R,
  // Borenstein and Feng 1996): the nominal radius times these is what the
  // odometry takes each wheel's radius to be.
  double left_wheel_scale = 1.0;
  double right_wheel_scale = 1.0;

  // Empty when valid, otherwise a message naming the first bad field.
  std::string validate() const;
  // Distance rolled by a wheel of the nominal radius for a tick increment.
  double ticks_to_metres(std::int64_t ticks) const;
  double metres_per_tick() const;
  // Δl and Δr of Eq 1.1: the distance each wheel rolled, with its scale.
  double left_ticks_to_metres(std::int64_t ticks) const { return left_wheel_scale * ticks_to_metres(ticks); }
  double right_ticks_to_metres(std::int64_t ticks) const { return right_wheel_scale * ticks_to_metres(ticks); }
};

}  // namespace driftlab
