// SPDX-License-Identifier: Apache-2.0
// What the systematic correction (§1.4.6) may still be off by, for the
// estimators that carry it in their state (augmented_gaussian_pose.h, and
// the sampled pose, a draw a sample): the robot's true motion is the
// corrected one off by
//   travel  Δs' = (1 + ε_s)·Δs
//   turn    Δθ' = (1 + ε_θ)·Δθ + ε_δ·Δs
// with ε ~ N(0, diag(σ_s², σ_θ², σ_δ²)) constant over a run, or wandering as
// a random walk whose variance grows per metre travelled (ε_s, ε_δ) and per
// radian turned (ε_θ).
#pragma once

namespace driftlab {

struct SystematicErrorPrior {
  double distance_scale_sigma = 0.0;
  double turn_scale_sigma = 0.0;
  double drift_sigma_rad_per_m = 0.0;
  double distance_scale_walk_per_m = 0.0;     // 1/m
  double turn_scale_walk_per_rad = 0.0;       // 1/rad
  double drift_walk_rad2_per_m3 = 0.0;        // (rad/m)² per m
};

}  // namespace driftlab
