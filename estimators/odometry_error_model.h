// SPDX-License-Identifier: Apache-2.0
// The notes' odometry error model (§1.4.3-1.4.5, Eq 1-8): range, turn and
// drift errors as variances that add over a motion,
//   var(s) = kR·s,   var(θ) = kθ·|Δθ| + kD·s,
// with s the distance moved and |Δθ| the amount turned (both ≥ 0). Stored in
// SI; the notes' units (mm²/m, deg²/deg, deg²/m) are for reports.
#pragma once

#include <string>

namespace driftlab {

struct OdometryErrorModel {
  double k_range_m2_per_m = 0.0;     // kR
  double k_turn_rad2_per_rad = 0.0;  // kθ
  double k_drift_rad2_per_m = 0.0;   // kD

  // Empty when every parameter is finite and ≥ 0, else a message naming it.
  std::string validate() const;
  double range_variance_m2(double distance_m) const;
  double heading_variance_rad2(double distance_m, double turned_rad) const;

  // The notes' units.
  double k_range_mm2_per_m() const { return k_range_m2_per_m * 1e6; }
  double k_turn_deg2_per_deg() const;
  double k_drift_deg2_per_m() const;
  // "kR = 2e-06 m²/m (2 mm²/m), kθ = ... (... deg²/deg), kD = ... (... deg²/m)"
  std::string describe() const;
};

// Systematic correction of odometry (§1.4.6): multiply the encoder distance
// and turn by the scales, and add the heading the robot drifts by per metre
// driven (signed: tyres of unequal size drift the opposite way in reverse).
struct OdometryCorrection {
  double distance_scale = 1.0;
  double turn_scale = 1.0;
  double drift_rad_per_m = 0.0;
};

}  // namespace driftlab
