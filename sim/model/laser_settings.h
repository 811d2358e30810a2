// SPDX-License-Identifier: Apache-2.0
// The robot's laser as a scenario or replay config describes it (`laser:`):
// whether it runs, and the physics of its readings, the four parts of the
// beam model (estimators/laser_beam_model.h). Its geometry (beams, field of
// view, rate, range) is the URDF's <laser>; the simulated scanner reads by
// both, and a filter starts its own laser model from them.
#pragma once

#include <cmath>

#include "estimators/laser_beam_model.h"
#include "estimators/laser_scan.h"
#include "estimators/planar_pose.h"
#include "sim/model/robot_description.h"

namespace driftlab {

struct LaserSettings {
  bool enabled = false;
  // The simulated scanner's readings: a hit with 1 cm noise, now and then a
  // short reading (people, chair legs), a failure or a random reading.
  LaserBeamModelParameters model;
};

// The scanner as the estimators see it: the mount's geometry, present when enabled.
inline LaserGeometry laser_geometry(const RobotDescription& robot, const LaserSettings& settings) {
  LaserGeometry g;
  if (!robot.laser || !settings.enabled) return g;
  const LaserMount& mount = *robot.laser;
  g.present = true;
  const auto& X = mount.X_base_laser;
  g.X_base_laser = planar(X);
  g.beams = mount.beams;
  g.angle_min_rad = -0.5 * mount.fov_rad;
  g.angle_increment_rad = mount.beams > 1 ? mount.fov_rad / (mount.beams - 1) : 0.0;
  g.range_min_m = mount.range_min_m;
  g.range_max_m = mount.range_max_m;
  g.period_s = 1.0 / mount.rate_hz;
  return g;
}

}  // namespace driftlab
