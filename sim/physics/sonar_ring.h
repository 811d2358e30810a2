// SPDX-License-Identifier: Apache-2.0
// The robot's sonar ring in the simulator: the transducers of its URDF fire
// one per slot in index order (default a 40 ms slot, so a 16-sonar ring
// takes 0.64 s and the readings come from different poses as the robot
// moves). Each beam is a cone sampled by several Bullet rays against walls
// and boxes; cone_echo() turns their hits into the (d, φ) of the nearest
// surface that returns the pulse, and the reading is drawn from the sonar
// model's generative story with the simulator's own parameters: Gaussian
// range noise, Poisson false positives, multi-reflections beyond the
// reflection limit, or no echo at all (the maximum range).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "estimators/random_stream.h"
#include "estimators/sonar_beam.h"
#include "estimators/sonar_model.h"
#include "estimators/sonar_reading.h"
#include "sim/model/sonar_settings.h"
#include "sim/physics/physics_world.h"
#include "sim/model/robot_description.h"

namespace driftlab {

class SonarRing {
 public:
  SonarRing(PhysicsWorld& physics, const RobotDescription& robot, const SonarSettings& settings, RandomStream random);

  // Fires the next transducer in order from the robot's true pose.
  SonarReading fire(double t_s, const Eigen::Isometry3d& X_map_base, SonarReturnKind* kind = nullptr);
  // Fires a given transducer.
  SonarReading fire_transducer(int transducer, double t_s, const Eigen::Isometry3d& X_map_base,
                               SonarReturnKind* kind = nullptr);
  // What a transducer's cone sees from a base pose (Bullet rays), before noise.
  BeamEcho cone(int transducer, const Eigen::Isometry3d& X_map_base) const;
  int transducer_count() const { return static_cast<int>(mounts_.size()); }
  const SonarModel& model() const { return model_; }

 private:
  PhysicsWorld& physics_;
  std::vector<Eigen::Isometry3d> mounts_;  // X_base_sonar
  SonarSettings settings_;
  SonarModel model_;
  std::vector<double> offsets_;
  RandomStream random_;
  int next_ = 0;
};

}  // namespace driftlab
