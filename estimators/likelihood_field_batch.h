// SPDX-License-Identifier: Apache-2.0
// The likelihood field's score of one scan at many scanner poses: for each
// pose i, Σ over the beams b, in beam order, of the field's log-likelihood
// at the beam's endpoint, (x_i + c_i·u_b − s_i·v_b, y_i + s_i·u_b + c_i·v_b)
// with (u_b, v_b) the endpoint in the scanner's frame. The vector paths put
// one pose in each lane and walk the beams as the plain loop does, so each
// pose's sum is the plain loop's to the bit, on every path (simd_path.h).
// The batch is the laser's sensor update's inner loop: at 30 beams a pose,
// four table reads a beam, it is most of a filter's time on the laser.
#pragma once

#include <cstddef>

#include "estimators/likelihood_field.h"
#include "estimators/simd_path.h"

namespace driftlab {

// `count` scanner poses in the map frame, as parallel arrays.
struct ScannerPoses {
  const double* x_m;
  const double* y_m;
  const double* cos_theta;
  const double* sin_theta;
  std::size_t count;
};

// The endpoints of a scan's beams in the scanner's frame (m), `count` of each.
struct BeamEndpoints {
  const double* u_m;
  const double* v_m;
  std::size_t count;
};

// sums[i] = Σ_b log p(endpoint of beam b at pose i), i < poses.count, by
// `path` (std::invalid_argument when this processor lacks it).
void sum_field_log_likelihoods(const LikelihoodField::Lookup& field, const BeamEndpoints& beams,
                               const ScannerPoses& poses, double* sums, SimdPath path);

}  // namespace driftlab
