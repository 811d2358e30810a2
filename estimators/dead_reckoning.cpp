// SPDX-License-Identifier: Apache-2.0
#include "estimators/dead_reckoning.h"

#include <cmath>
#include <utility>

namespace driftlab {

Pose2 integrate_increment(const Pose2& X_map_base, double delta_s_m, double delta_theta_rad,
                          OdometryIntegration integration) {
  const double theta = X_map_base.theta_rad;
  Pose2 next = X_map_base;
  if (integration == OdometryIntegration::kArc) {
    // Chord of the arc: length Δs·sin(Δθ/2)/(Δθ/2), at heading θ + Δθ/2.
    const double half_turn = 0.5 * delta_theta_rad;
    const double sinc = std::abs(half_turn) < 1e-4 ? 1.0 - half_turn * half_turn / 6.0
                                                   : std::sin(half_turn) / half_turn;
    next.x_m += delta_s_m * sinc * std::cos(theta + half_turn);
    next.y_m += delta_s_m * sinc * std::sin(theta + half_turn);
  } else {
    // The notes' step: straight at the old heading θ, then turn.
    next.x_m += delta_s_m * std::cos(theta);
    next.y_m += delta_s_m * std::sin(theta);
  }
  next.theta_rad = wrap_angle(theta + delta_theta_rad);
  return next;
}

DeadReckoning::DeadReckoning(std::string name, DiffDriveGeometry geometry, Pose2 X_map_base_start,
                             OdometryIntegration integration, OdometryCorrection correction)
    : OdometryDrivenEstimator(std::move(name), geometry, correction),
      integration_(integration),
      X_map_base_(X_map_base_start) {}

void DeadReckoning::on_increment(const OdometryIncrement& step) {
  X_map_base_ = integrate_increment(X_map_base_, step.delta_s_m, step.delta_theta_rad, integration_);
  travelled_m_ += std::abs(step.delta_s_m);
  turned_rad_ += std::abs(step.delta_theta_rad);
}

}  // namespace driftlab
