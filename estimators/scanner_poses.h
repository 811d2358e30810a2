// SPDX-License-Identifier: Apache-2.0
// Where a filter's samples put the laser scanner: for each chosen sample,
// the scanner's position in the map frame, sample ∘ X_sample_scanner, and
// the cosine and sine of its heading, by the sine table (sine_table.h), laid
// out side by side for the likelihood field's batch (likelihood_field_batch.h).
// The vector paths do the table's operations lane by lane in its order: the
// same bits as SineTable::sincos and Pose2's arithmetic on every path.
#pragma once

#include <cstddef>
#include <cstdint>

#include "estimators/likelihood_field_batch.h"
#include "estimators/pose2.h"
#include "estimators/simd_path.h"

namespace driftlab {

// Where the scanner poses go: `count` of each, written from index 0.
struct ScannerPoseArrays {
  double* x_m;
  double* y_m;
  double* cos_theta;
  double* sin_theta;
};

// For k < count: sample = samples[chosen[k]]; the scanner at
//   x = (sample.x + c·X.x) − s·X.y,  y = (sample.y + s·X.x) + c·X.y,
//   heading sample.θ + X.θ,
// with (c, s) the table's cos and sin of sample.θ. std::invalid_argument
// for a path this processor lacks.
void scanner_poses_of(const Pose2* samples, const std::uint32_t* chosen, std::size_t count,
                      const Pose2& X_sample_scanner, const ScannerPoseArrays& out, SimdPath path);

}  // namespace driftlab
