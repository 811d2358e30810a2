// SPDX-License-Identifier: Apache-2.0
// The Bullet world of a run: an infinite floor whose friction follows the
// world's floor regions, static walls and boxes, and a fixed time step.
// Owns every Bullet object it creates; not copyable or movable, because
// Bullet objects point at each other and at this world.
#pragma once

#include <memory>
#include <vector>

#include "estimators/map2d.h"
#include "sim/physics/physics_settings.h"
#include "sim/model/world_description.h"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btDiscreteDynamicsWorld;
class btRigidBody;
class btConstraintSolver;
class btMLCPSolverInterface;

namespace driftlab {

// Collision groups: wheels touch only the floor (their contact must be the
// tyre's centre line, nothing else); the chassis touches floor and obstacles.
enum CollisionGroup : int {
  kFloorGroup = 1 << 0,
  kObstacleGroup = 1 << 1,
  kChassisGroup = 1 << 2,
  kWheelGroup = 1 << 3,
};

class PhysicsWorld {
 public:
  PhysicsWorld(WorldDescription world, const PhysicsSettings& settings);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Advances the simulation by one fixed step.
  void step();
  double step_s() const { return settings_.step_s; }
  btDiscreteDynamicsWorld& dynamics() { return *dynamics_; }
  const WorldDescription& world() const { return world_; }
  // The footprints of the static walls and boxes, read back from Bullet.
  std::vector<MapRectangle> obstacle_footprints() const;

 private:
  void add_static_box(const MapRectangle& footprint, double height_m);

  WorldDescription world_;
  PhysicsSettings settings_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMLCPSolverInterface> mlcp_;
  std::unique_ptr<btConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies_;
};

}  // namespace driftlab
