// SPDX-License-Identifier: Apache-2.0
// Maximum-likelihood fit of the odometry error model (§1.4, Eq 1-8) to a log
// with ground truth. The log is cut into windows; in each, odometry's motion
// is compared with the truth's, and the errors are taken as independent
// zero-mean normals with the model's variances:
//   distance error  e_s = d_true − c_s·d_odo             var = kR·s
//   heading error   e_θ = θ_true − (c_θ·θ_odo + δ·S)     var = kθ·a + kD·s
// with s and a the distance travelled and the amount turned by odometry in
// the window, S the signed travel, d the signed chord of the window's motion,
// and c_s, c_θ, δ the systematic correction (§1.4.6), fitted too when asked
// (else 1, 1, 0). A chord's error mixes in turn errors when the window turns,
// so kR uses only windows that turn less than a bound.
#pragma once

#include <cstddef>
#include <vector>

#include "estimators/odometry_error_model.h"

namespace driftlab {

struct MotionWindow {
  double travelled_m = 0.0;      // s = Σ|Δs| of odometry
  double turned_rad = 0.0;       // a = Σ|Δθ|
  double signed_travel_m = 0.0;  // S = ΣΔs
  double odometry_distance_m = 0.0;  // d_odo: the signed chord (negative backwards)
  double odometry_turn_rad = 0.0;    // θ_odo: net Δθ
  double true_distance_m = 0.0;      // d_true, signed along the odometry's direction
  double true_turn_rad = 0.0;        // θ_true
};

// A fitted value with its 95% interval.
struct FittedParameter {
  double value = 0.0;
  double low = 0.0;
  double high = 0.0;
};

struct ErrorModelFit {
  std::size_t range_windows = 0;    // windows used for kR (and c_s)
  std::size_t heading_windows = 0;  // windows used for kθ, kD (and c_θ, δ)
  FittedParameter k_range_m2_per_m;     // χ² interval
  FittedParameter k_turn_rad2_per_rad;  // Wald interval from the Fisher information
  FittedParameter k_drift_rad2_per_m;
  bool systematic = false;
  FittedParameter distance_scale;   // c_s
  FittedParameter turn_scale;       // c_θ
  FittedParameter drift_rad_per_m;  // δ
  int iterations = 0;               // of the alternating fit, until it settled

  OdometryErrorModel model() const;
  OdometryCorrection correction() const;
};

struct ErrorModelFitOptions {
  bool systematic = false;
  double min_travel_m = 0.02;         // windows travelling less say nothing of kR
  double max_turn_for_range_rad = 0.1;
};

// Needs at least 3 range windows and 3 heading windows with motion; throws
// std::invalid_argument otherwise.
ErrorModelFit fit_error_model(const std::vector<MotionWindow>& windows, const ErrorModelFitOptions& options = {});

}  // namespace driftlab
