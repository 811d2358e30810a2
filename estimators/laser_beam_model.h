// SPDX-License-Identifier: Apache-2.0
// The beam model of a laser range finder (Thrun, Burgard and Fox,
// Probabilistic Robotics, §6.3): p(z | z*) of a reading z from a beam whose
// nearest surface lies at z*, a mixture of four parts:
//  - the hit: N(z*, σ²) truncated to [0, z_max] and renormalized;
//  - a short reading off something the map does not hold: λ·e^{−λz},
//    renormalized over [0, z*];
//  - a failure: the max-range reading z_max (a point mass);
//  - a random reading, uniform over [0, z_max).
// One departure from the book: a beam with no surface within range (z* at
// or past z_max) returns nothing, so its hit share is max-range mass too
// (the book would spread it as a Gaussian about z_max), and it has no short
// readings' share either unless an unmapped obstacle makes one: its short
// share stays a short reading over [0, z_max]. The density over [0, z_max)
// plus the max-range mass is one.
#pragma once

#include <string>

#include "estimators/random_stream.h"

namespace driftlab {

struct LaserBeamModelParameters {
  double z_hit = 0.9;
  double z_short = 0.05;
  double z_max = 0.03;
  double z_rand = 0.02;
  double sigma_hit_m = 0.01;
  double lambda_short_per_m = 1.0;
  double range_max_m = 8.0;

  // Empty when valid (weights ≥ 0 summing to 1 within 1e-9; σ in (0,
  // range_max]; λ > 0; range_max > 0), else a message naming the first bad field.
  std::string validate() const;
};

enum class LaserReturnKind { kHit, kShort, kMaxRange, kRandom };

class LaserBeamModel {
 public:
  explicit LaserBeamModel(const LaserBeamModelParameters& parameters);  // std::invalid_argument unless valid

  // Density (1/m) of a reading z in [0, z_max); 0 outside it. z* ≥ z_max
  // (or infinite): no surface within range.
  double density(double z_m, double z_true_m) const;
  // Probability of the max-range reading.
  double max_range_mass(double z_true_m) const;
  // What a filter multiplies in: the density below z_max, the mass at it.
  double likelihood(double z_m, double z_true_m) const;
  // The probability of a reading in [a, b) ⊂ [0, z_max), in closed form.
  double mass_between(double a_m, double b_m, double z_true_m) const;
  // A reading drawn by the mixture's story.
  double sample(double z_true_m, RandomStream& random, LaserReturnKind* kind = nullptr) const;
  const LaserBeamModelParameters& parameters() const { return p_; }

 private:
  LaserBeamModelParameters p_;
};

}  // namespace driftlab
