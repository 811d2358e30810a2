// SPDX-License-Identifier: Apache-2.0
#include "sim/physics/laser_scanner.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <btBulletDynamicsCommon.h>

namespace driftlab {

namespace {
LaserGeometry checked_geometry(const RobotDescription& robot, const LaserSettings& settings) {
  if (!robot.laser) throw std::invalid_argument("the robot's URDF has no <laser>");
  LaserSettings on = settings;
  on.enabled = true;
  return laser_geometry(robot, on);
}
}  // namespace

LaserScanner::LaserScanner(PhysicsWorld& physics, const RobotDescription& robot, const LaserSettings& settings,
                           RandomStream random)
    : physics_(physics),
      X_base_laser_(robot.laser ? robot.laser->X_base_laser : Eigen::Isometry3d::Identity()),
      geometry_(checked_geometry(robot, settings)),
      model_(settings.model),
      random_(std::move(random)) {}

std::vector<double> LaserScanner::true_ranges(const Eigen::Isometry3d& X_map_base) const {
  const Eigen::Isometry3d X_map_laser = X_map_base * X_base_laser_;
  const Eigen::Vector3d from = X_map_laser.translation();
  const double range = geometry_.range_max_m;
  std::vector<double> out(static_cast<std::size_t>(geometry_.beams));
  for (int b = 0; b < geometry_.beams; ++b) {
    const double angle = geometry_.beam_angle_rad(b);
    // In the scanner's plane, kept level as the chassis pitches.
    Eigen::Vector3d direction = X_map_laser.linear() * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    direction.z() = 0.0;
    direction.normalize();
    const Eigen::Vector3d to = from + range * direction;
    btCollisionWorld::ClosestRayResultCallback result(btVector3(from.x(), from.y(), from.z()), btVector3(to.x(), to.y(), to.z()));
    result.m_collisionFilterGroup = kChassisGroup;  // a beam hits what the chassis would
    result.m_collisionFilterMask = kObstacleGroup;
    physics_.dynamics().rayTest(result.m_rayFromWorld, result.m_rayToWorld, result);
    out[static_cast<std::size_t>(b)] =
        result.hasHit() ? result.m_closestHitFraction * range : std::numeric_limits<double>::infinity();
  }
  return out;
}

LaserScan LaserScanner::scan(double t_s, const Eigen::Isometry3d& X_map_base, std::vector<LaserReturnKind>* kinds) {
  const std::vector<double> z_true = true_ranges(X_map_base);
  LaserScan scan;
  scan.t_s = t_s;
  scan.ranges_m.resize(z_true.size());
  if (kinds) kinds->resize(z_true.size());
  for (std::size_t b = 0; b < z_true.size(); ++b) {
    LaserReturnKind kind;
    const double z = model_.sample(z_true[b], random_, &kind);
    // As a float (the message's type), below the maximum unless it is the maximum.
    float reading = static_cast<float>(z);
    if (kind != LaserReturnKind::kMaxRange && !(kind == LaserReturnKind::kHit && z >= geometry_.range_max_m) &&
        static_cast<double>(reading) >= geometry_.range_max_m) {
      reading = std::nextafter(static_cast<float>(geometry_.range_max_m), 0.0f);
    }
    // Nearer than the scanner can measure: no range, but 0, below range_min
    // as a driver reports it, for every reader to discard (REP 117).
    if (static_cast<double>(reading) < geometry_.range_min_m) reading = 0.0f;
    scan.ranges_m[b] = reading;
    if (kinds) (*kinds)[b] = kind;
  }
  return scan;
}

}  // namespace driftlab
