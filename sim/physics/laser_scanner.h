// SPDX-License-Identifier: Apache-2.0
// The robot's laser in the simulator: one scan a period, each beam a Bullet
// ray in the scanner's level plane against walls and boxes (taller than the
// plane: a desk lower than the scanner is not seen), its reading drawn from
// the beam model's four parts with the simulator's parameters.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "estimators/laser_beam_model.h"
#include "estimators/laser_scan.h"
#include "estimators/random_stream.h"
#include "sim/model/laser_settings.h"
#include "sim/model/robot_description.h"
#include "sim/physics/physics_world.h"

namespace driftlab {

class LaserScanner {
 public:
  // std::invalid_argument when the robot has no laser.
  LaserScanner(PhysicsWorld& physics, const RobotDescription& robot, const LaserSettings& settings, RandomStream random);

  // A scan from the robot's true pose; `kinds`, when given, gets what made each reading.
  LaserScan scan(double t_s, const Eigen::Isometry3d& X_map_base, std::vector<LaserReturnKind>* kinds = nullptr);
  // Each beam's distance to the nearest surface along it (Bullet rays),
  // +inf where there is none within range: the z* of the beam model.
  std::vector<double> true_ranges(const Eigen::Isometry3d& X_map_base) const;
  const LaserGeometry& geometry() const { return geometry_; }
  const LaserBeamModel& model() const { return model_; }

 private:
  PhysicsWorld& physics_;
  Eigen::Isometry3d X_base_laser_;
  LaserGeometry geometry_;
  LaserBeamModel model_;
  RandomStream random_;
};

}  // namespace driftlab
