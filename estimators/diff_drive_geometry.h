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

  // Empty when valid, otherwise a message naming the first bad field.
  std::string validate() const;
  // Distance rolled by a wheel for a tick increment (the wheel's Δl or Δr).
  double ticks_to_metres(std::int64_t ticks) const;
  double metres_per_tick() const;
};

}  // namespace driftlab
