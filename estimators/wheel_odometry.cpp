// SPDX-License-Identifier: Apache-2.0
#include "estimators/wheel_odometry.h"

#include <cmath>

namespace driftlab {

OdometryIncrement wheel_increment(const DiffDriveGeometry& geometry, const EncoderReading& previous,
                                  const EncoderReading& current, const OdometryCorrection& correction) {
  const double delta_left_m = geometry.left_ticks_to_metres(current.left_ticks - previous.left_ticks);
  const double delta_right_m = geometry.right_ticks_to_metres(current.right_ticks - previous.right_ticks);
  OdometryIncrement increment;
  increment.delta_s_m = correction.distance_scale * 0.5 * (delta_right_m + delta_left_m);
  increment.delta_theta_rad = correction.turn_scale * (delta_right_m - delta_left_m) / geometry.wheel_separation_m +
                              correction.drift_rad_per_m * increment.delta_s_m;
  return increment;
}

OdometryIncrement corrected_increment(const OdometryIncrement& raw, const OdometryCorrection& correction) {
  OdometryIncrement increment = raw;
  increment.delta_s_m = correction.distance_scale * raw.delta_s_m;
  increment.delta_theta_rad = correction.turn_scale * raw.delta_theta_rad + correction.drift_rad_per_m * increment.delta_s_m;
  if (!raw.added.is_zero()) {
    // J = [[a, 0], [a·d, b]] with a the distance scale, b the turn scale, d the drift.
    const double js = correction.distance_scale;
    const double jt_s = correction.drift_rad_per_m * correction.distance_scale, jt_t = correction.turn_scale;
    const IncrementVariance& c = raw.added;
    increment.added.s_m2 = js * js * c.s_m2;
    increment.added.s_theta_m_rad = js * (jt_s * c.s_m2 + jt_t * c.s_theta_m_rad);
    increment.added.theta_rad2 = jt_s * jt_s * c.s_m2 + 2.0 * jt_s * jt_t * c.s_theta_m_rad + jt_t * jt_t * c.theta_rad2;
  }
  return increment;
}

OdometryIncrement increment_between(const Pose2& X_map_a, const Pose2& X_map_b) {
  OdometryIncrement increment;
  const double dx = X_map_b.x_m - X_map_a.x_m, dy = X_map_b.y_m - X_map_a.y_m;
  increment.delta_theta_rad = wrap_angle(X_map_b.theta_rad - X_map_a.theta_rad);
  const double distance = std::hypot(dx, dy);
  if (distance == 0.0) return increment;
  double alpha = wrap_angle(std::atan2(dy, dx) - X_map_a.theta_rad);
  double s = distance;
  if (std::abs(alpha) > M_PI / 2.0) {
    s = -distance;
    alpha = wrap_angle(alpha + M_PI);
  }
  increment.delta_s_m = s;
  increment.alpha_rad = alpha;
  return increment;
}

OdometryIncrement arc_increment_between(const Pose2& X_map_a, const Pose2& X_map_b) {
  OdometryIncrement increment;
  const double dx = X_map_b.x_m - X_map_a.x_m, dy = X_map_b.y_m - X_map_a.y_m;
  increment.delta_theta_rad = wrap_angle(X_map_b.theta_rad - X_map_a.theta_rad);
  const double chord = std::hypot(dx, dy);
  if (chord == 0.0) return increment;
  const double half_turn = 0.5 * increment.delta_theta_rad;
  double alpha = wrap_angle(std::atan2(dy, dx) - (X_map_a.theta_rad + half_turn));
  double sign = 1.0;
  if (std::abs(alpha) > M_PI / 2.0) {  // backwards
    sign = -1.0;
    alpha = wrap_angle(alpha + M_PI);
  }
  // The arc's length from its chord: chord = Δs·sin(Δθ/2)/(Δθ/2).
  const double sinc = std::abs(half_turn) < 1e-4 ? 1.0 - half_turn * half_turn / 6.0 : std::sin(half_turn) / half_turn;
  increment.delta_s_m = sign * chord / sinc;
  increment.alpha_rad = alpha;
  return increment;
}

Pose2 apply_increment(const Pose2& X_map_base, const OdometryIncrement& increment) {
  const double direction = X_map_base.theta_rad + increment.alpha_rad;
  return {X_map_base.x_m + increment.delta_s_m * std::cos(direction),
          X_map_base.y_m + increment.delta_s_m * std::sin(direction),
          wrap_angle(X_map_base.theta_rad + increment.delta_theta_rad)};
}

}  // namespace driftlab
