// SPDX-License-Identifier: Apache-2.0
// Wheel odometry increments (Eq 1.1) and how an increment moves a pose
// (§1.3.3; §3.4's extended motion, whose direction differs from the heading).
#pragma once

#include "estimators/diff_drive_geometry.h"
#include "estimators/encoder_reading.h"
#include "estimators/odometry_error_model.h"
#include "estimators/pose2.h"

namespace driftlab {

// The covariance of (Δs, Δθ) a reported motion carries beyond what the
// estimator's error model adds: a gap in a velocity log bridged from the
// speeds either side (odometry_log.h). Zero for a motion measured whole.
struct IncrementVariance {
  double s_m2 = 0.0;
  double theta_rad2 = 0.0;
  double s_theta_m_rad = 0.0;
  bool is_zero() const { return s_m2 == 0.0 && theta_rad2 == 0.0 && s_theta_m_rad == 0.0; }
  IncrementVariance& operator+=(const IncrementVariance& other) {
    s_m2 += other.s_m2;
    theta_rad2 += other.theta_rad2;
    s_theta_m_rad += other.s_theta_m_rad;
    return *this;
  }
};

// A motion in the robot's frame: travel Δs in the direction α off the heading
// (α = 0 for a short move, §1.3.3), and turn by Δθ.
struct OdometryIncrement {
  OdometryIncrement() = default;
  OdometryIncrement(double delta_s_m, double delta_theta_rad, double alpha_rad = 0.0, IncrementVariance added = {})
      : delta_s_m(delta_s_m), delta_theta_rad(delta_theta_rad), alpha_rad(alpha_rad), added(added) {}
  double delta_s_m = 0.0;
  double delta_theta_rad = 0.0;
  double alpha_rad = 0.0;
  IncrementVariance added;  // the report's own uncertainty (zero unless bridged)
};

// Eq 1.1 from two encoder readings: Δθ = (Δr − Δl)/d, Δs = (Δr + Δl)/2, then
// the systematic correction: Δs·distance_scale, Δθ·turn_scale + drift·Δs.
OdometryIncrement wheel_increment(const DiffDriveGeometry& geometry, const EncoderReading& previous,
                                  const EncoderReading& current, const OdometryCorrection& correction = {});

// The same correction applied to an increment a robot's odometry reported
// (a log's Δs, Δθ): Δs·distance_scale, Δθ·turn_scale + drift·Δs; its added
// variance carried through the same linear map (J·C·Jᵀ).
OdometryIncrement corrected_increment(const OdometryIncrement& raw, const OdometryCorrection& correction);

// The increment that takes X_map_a to X_map_b as one extended motion (§3.4):
// α is the direction of travel minus θ_a; a motion that points backwards
// (|α| > π/2) gets a negative Δs and α measured from the rear.
OdometryIncrement increment_between(const Pose2& X_map_a, const Pose2& X_map_b);

// The wheel motion whose arc takes X_map_a to X_map_b, as Eq 1.1 would have
// measured it: Δs the arc's length (its chord over sinc(Δθ/2)), Δθ, and α
// the chord's direction off the arc's mid heading θ_a + Δθ/2 (0 for a
// motion that was an arc; a sideways slip shows here). A robot's odometry
// poses become increments so (a log's `poses`, a bag's nav_msgs/Odometry).
OdometryIncrement arc_increment_between(const Pose2& X_map_a, const Pose2& X_map_b);
// Eq 3-7 without noise: x + Δs·cos(θ + α), y + Δs·sin(θ + α), θ + Δθ.
Pose2 apply_increment(const Pose2& X_map_base, const OdometryIncrement& increment);

}  // namespace driftlab
