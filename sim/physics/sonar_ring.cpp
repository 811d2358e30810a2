// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/sonar_ring.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <btBulletDynamicsCommon.h>

namespace driftlab {

SonarRing::SonarRing(PhysicsWorld& physics, const RobotDescription& robot, const SonarSettings& settings,
                     RandomStream random)
    : physics_(physics),
      settings_(settings),
      model_(settings.model),
      offsets_(cone_ray_offsets(settings.cone_half_angle_rad, settings.rays_per_cone)),
      random_(std::move(random)) {
  for (const SonarMount& mount : robot.sonars) mounts_.push_back(mount.X_base_sonar);
  if (mounts_.empty()) throw std::invalid_argument("the robot's URDF names no sonar transducers");
}

BeamEcho SonarRing::cone(int transducer, const Eigen::Isometry3d& X_map_base) const {
  const Eigen::Isometry3d X_map_sonar = X_map_base * mounts_.at(static_cast<std::size_t>(transducer));
  const Eigen::Vector3d from = X_map_sonar.translation();
  const double range = settings_.model.max_range_m;
  std::vector<RayHit> hits;
  for (const double offset : offsets_) {
    // Along the transducer's x axis, turned by the offset about its z axis, kept horizontal.
    Eigen::Vector3d direction = X_map_sonar.linear() * Eigen::Vector3d(std::cos(offset), std::sin(offset), 0.0);
    direction.z() = 0.0;
    direction.normalize();
    const Eigen::Vector3d to = from + range * direction;
    btCollisionWorld::ClosestRayResultCallback result(btVector3(from.x(), from.y(), from.z()),
                                                      btVector3(to.x(), to.y(), to.z()));
    result.m_collisionFilterGroup = kChassisGroup;  // a sonar sees what the chassis would hit
    result.m_collisionFilterMask = kObstacleGroup;
    physics_.dynamics().rayTest(result.m_rayFromWorld, result.m_rayToWorld, result);
    RayHit hit;
    if (result.hasHit()) {
      hit.hit = true;
      hit.distance_m = result.m_closestHitFraction * range;
      const btVector3& n = result.m_hitNormalWorld;
      const double cos_incidence = std::abs(direction.x() * n.x() + direction.y() * n.y() + direction.z() * n.z());
      hit.incidence_rad = std::acos(std::min(1.0, cos_incidence));
    } else {
      hit.distance_m = range;
    }
    hits.push_back(hit);
  }
  return cone_echo(hits, settings_.model.reflection_limit_rad);
}

SonarReading SonarRing::fire_transducer(int transducer, double t_s, const Eigen::Isometry3d& X_map_base,
                                        SonarReturnKind* kind) {
  const BeamEcho echo = cone(transducer, X_map_base);
  // No surface within range: an echo can only be a false positive.
  const double d = echo.surface ? echo.distance_m : std::numeric_limits<double>::infinity();
  const double sampled = model_.sample(d, echo.surface ? echo.incidence_rad : 0.0, random_, kind);
  const double max_range_m = settings_.model.max_range_m;
  if (sampled >= max_range_m) return {t_s, transducer, max_range_m, true};
  // A range is reported as a float32, as sonar drivers and sensor_msgs/Range do
  // (so it survives a bag bit for bit), and stays below the maximum range.
  float range = static_cast<float>(sampled);
  while (static_cast<double>(range) >= max_range_m) range = std::nextafter(range, 0.0f);
  return {t_s, transducer, static_cast<double>(range), false};
}

SonarReading SonarRing::fire(double t_s, const Eigen::Isometry3d& X_map_base, SonarReturnKind* kind) {
  const int transducer = next_;
  next_ = (next_ + 1) % transducer_count();
  return fire_transducer(transducer, t_s, X_map_base, kind);
}

}  // namespace driftlab
