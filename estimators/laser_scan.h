// SPDX-License-Identifier: Apache-2.0
// A planar laser range finder (a SICK LMS-200, a Hokuyo): its geometry as an
// estimator sees it, and one scan, laid out as sensor_msgs/LaserScan holds
// them: beams counter-clockwise from angle_min about the scanner's z axis.
#pragma once

#include <vector>

#include "estimators/pose2.h"

namespace driftlab {

struct LaserGeometry {
  bool present = false;          // false: the robot has no laser, or it is off
  Pose2 X_base_laser;            // the scanner's frame in base_link (beam 0 at angle_min about its z)
  int beams = 0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 8.0;      // the reading of a beam that returned nothing
  double period_s = 0.1;         // between scans
  double beam_angle_rad(int beam) const { return angle_min_rad + beam * angle_increment_rad; }
};

struct LaserScan {
  double t_s = 0.0;
  // One a beam; range_max_m where nothing returned. Float, as the message's.
  std::vector<float> ranges_m;
};

}  // namespace driftlab
