// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/physics_world.h"

#include <mutex>

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>

#include "sim/model/world_map.h"

namespace driftlab {

namespace {

// Bullet calls this for every contact point it creates or refreshes on an
// object flagged CF_CUSTOM_MATERIAL_CALLBACK (only the floor is). It sets the
// point's friction from the surface under it, so floor regions need no
// separate bodies (and no seams between them). The floor's user pointer is
// its WorldDescription, so worlds in several threads do not interfere.
bool set_floor_contact_friction(btManifoldPoint& point, const btCollisionObjectWrapper* wrap0, int,
                                int, const btCollisionObjectWrapper* wrap1, int, int) {
  const btCollisionObject* object0 = wrap0->getCollisionObject();
  const btCollisionObject* object1 = wrap1->getCollisionObject();
  const bool floor_is_0 = object0->getCollisionFlags() & btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK;
  const btCollisionObject* floor = floor_is_0 ? object0 : object1;
  const btCollisionObject* other = floor_is_0 ? object1 : object0;
  const auto* world = static_cast<const WorldDescription*>(floor->getUserPointer());
  const btVector3& p = floor_is_0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
  point.m_combinedFriction = world->surface_at(p.x(), p.y()).friction * other->getFriction();
  return true;
}

void install_contact_callback() {
  static std::once_flag once;
  std::call_once(once, [] { gContactAddedCallback = set_floor_contact_friction; });
}

}  // namespace

PhysicsWorld::PhysicsWorld(WorldDescription world, const PhysicsSettings& settings)
    : world_(std::move(world)), settings_(settings) {
  install_contact_callback();
  collision_configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_configuration_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  switch (settings_.solver) {
    case ConstraintSolverKind::kSequentialImpulse:
      solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
      break;
    case ConstraintSolverKind::kDantzig:
      mlcp_ = std::make_unique<btDantzigSolver>();
      solver_ = std::make_unique<btMLCPSolver>(mlcp_.get());
      break;
  }
  dynamics_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), collision_configuration_.get());
  dynamics_->setGravity(btVector3(0, 0, -settings_.gravity_m_s2));
  dynamics_->getSolverInfo().m_numIterations = settings_.solver_iterations;

  // The floor: the plane z = 0, friction looked up per contact point.
  shapes_.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
  btRigidBody::btRigidBodyConstructionInfo floor_info(0.0, nullptr, shapes_.back().get());
  floor_info.m_friction = 1.0;
  static_bodies_.push_back(std::make_unique<btRigidBody>(floor_info));
  btRigidBody& floor = *static_bodies_.back();
  floor.setCollisionFlags(floor.getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
  floor.setUserPointer(&world_);
  dynamics_->addRigidBody(&floor, kFloorGroup, kChassisGroup | kWheelGroup);

  // The same rectangles as the estimators' map (world_map.h), given heights.
  for (const Wall& wall : world_.walls) add_static_box(wall_rectangle(wall), wall.height_m);
  for (const Box& box : world_.boxes) add_static_box(box_rectangle(box), box.size_m[2]);
}

PhysicsWorld::~PhysicsWorld() {
  // Bodies that others (a robot) added must already be gone; remove ours.
  for (auto& body : static_bodies_) dynamics_->removeRigidBody(body.get());
}

void PhysicsWorld::add_static_box(const MapRectangle& footprint, double height_m) {
  shapes_.push_back(std::make_unique<btBoxShape>(
      btVector3(footprint.half_extents_m.x(), footprint.half_extents_m.y(), 0.5 * height_m)));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shapes_.back().get());
  info.m_startWorldTransform.setOrigin(btVector3(footprint.center_m.x(), footprint.center_m.y(), 0.5 * height_m));
  info.m_startWorldTransform.setRotation(btQuaternion(btVector3(0, 0, 1), footprint.yaw_rad));
  info.m_friction = 0.5;
  static_bodies_.push_back(std::make_unique<btRigidBody>(info));
  dynamics_->addRigidBody(static_bodies_.back().get(), kObstacleGroup, kChassisGroup);
}

std::vector<MapRectangle> PhysicsWorld::obstacle_footprints() const {
  std::vector<MapRectangle> out;
  for (std::size_t i = 1; i < static_bodies_.size(); ++i) {  // [0] is the floor
    const btRigidBody& body = *static_bodies_[i];
    const btVector3 half = static_cast<const btBoxShape*>(body.getCollisionShape())->getHalfExtentsWithMargin();
    const btTransform& T = body.getWorldTransform();
    MapRectangle r;
    r.center_m = {T.getOrigin().x(), T.getOrigin().y()};
    r.half_extents_m = {half.x(), half.y()};
    btScalar yaw, pitch, roll;
    T.getBasis().getEulerZYX(yaw, pitch, roll);
    r.yaw_rad = yaw;
    out.push_back(r);
  }
  return out;
}

void PhysicsWorld::step() {
  // One internal step of exactly step_s: no interpolation, no substep logic.
  dynamics_->stepSimulation(settings_.step_s, 1, settings_.step_s);
}

}  // namespace driftlab
