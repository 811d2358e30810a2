// SPDX-License-Identifier: Apache-2.0
// The notes' calibration procedure (§1.4.6): from pairs of (encoder value,
// measured value) of repeated nominal moves (or turns), normalize each
// measurement to the nominal encoder value, take the mean as the systematic
// error and the sample variance (divisor n − 1, Eq 1-6) as the random error.
#pragma once

#include <vector>

namespace driftlab {

struct CalibrationPair {
  double encoder = 0.0;   // what odometry said (m, or rad for turns)
  double measured = 0.0;  // what was measured
};

struct CalibrationResult {
  std::vector<double> normalized;  // x_r = x_m · nominal / x_e
  double mean_normalized = 0.0;    // x̂_r
  // x̂_r / nominal: multiply encoder values by it to remove the systematic error.
  double systematic_scale = 1.0;
  double sample_variance = 0.0;    // of the normalized values (unit²)
  // sample_variance / nominal: kR in m²/m from 1 m moves, kθ in rad²/rad from turns.
  double variance_per_unit = 0.0;
  // 95% interval of variance_per_unit (chi-square with n − 1 degrees of freedom).
  double variance_per_unit_low = 0.0;
  double variance_per_unit_high = 0.0;
  // 95% interval of systematic_scale (Student's t with n − 1 degrees of freedom).
  double systematic_scale_low = 1.0;
  double systematic_scale_high = 1.0;
};

// Needs at least two pairs and nonzero encoder values; throws std::invalid_argument otherwise.
CalibrationResult calibrate(const std::vector<CalibrationPair>& pairs, double nominal);

}  // namespace driftlab
