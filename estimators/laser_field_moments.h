// SPDX-License-Identifier: Apache-2.0
// What the likelihood field's score of a scan should be if the samples are
// right: its mean and variance at a pose, for the laser's consistency test
// (consistency_monitor.h), as the sonar model's own moments are for the sonar.
//
// The field scores a beam by ℓ(e) = log(z_hit·N(d(e); 0, σ²) + z_rand/z_max),
// d(e) the distance from the beam's endpoint e to the nearest obstacle. At a
// pose whose beam meets the map at z*, a reading z follows the beam model
// p(z | z*) (laser_beam_model.h: hit, short, max, random), and the endpoint
// is the pose's point plus z along the beam. The field leaves a max-range
// reading (and one below the minimum range) out, so a beam it scores has
// z in [z_min, z_max), and
//   E[ℓ] = ∫ p(z | z*) ℓ(e(z)) dz / P(z_min ≤ z < z_max),
// E[ℓ²] alike, Var ℓ = E[ℓ²] − E[ℓ]². The integral is a sum over bins of
// the model's closed-form mass (mass_between), each bin's ℓ read at its
// middle: bins of σ/4 within 5σ of z*, where the hit's mass lies, and of
// one field cell elsewhere (at most 1/400 of the range), where ℓ varies no
// faster than the field does.
// Beams given their own readings are independent under the model, so a
// scan's mean and variance are the sums over its beams.
#pragma once

#include "estimators/laser_beam_model.h"
#include "estimators/likelihood_field.h"

namespace driftlab {

struct FieldScoreMoments {
  double mean = 0.0;      // E[Σ log p], nats
  double variance = 0.0;  // Var[Σ log p], nats²
};

// One beam from (x, y) along the unit direction (dir_x, dir_y), whose
// surface lies at z_true_m (infinite for none within range), read by
// `sensor`; the field scores readings in [range_min_m, sensor's range_max).
// Nothing (zero, zero) when the model gives such readings no mass.
FieldScoreMoments field_beam_score_moments(const LikelihoodField& field, double cell_m, const LaserBeamModel& sensor,
                                           double x_m, double y_m, double dir_x, double dir_y, double z_true_m,
                                           double range_min_m);

}  // namespace driftlab
