// SPDX-License-Identifier: Apache-2.0
// `type: gaussian` (§4): the pose as a mean and a covariance, propagated by
// the error model's Jacobians and started from the setup's start covariance.
// With `systematic_prior:` (estimators/augmented_gaussian_pose.h), the
// systematic error the correction may still hold is carried in the state:
//   systematic_prior: {distance_scale_sigma: 0.01, turn_scale_sigma: 0.01, drift_sigma_rad_per_m: 0.001,
//                      distance_scale_walk_per_m: 0, turn_scale_walk_per_rad: 0, drift_walk_rad2_per_m3: 0}
// (each optional, default 0; at most 1 each: odometry_belief.h). `type: samples` takes it too.
#pragma once

#include <optional>

#include "estimators/augmented_gaussian_pose.h"
#include "sim/estimator_types/estimator_type.h"
#include "sim/estimator_types/odometry_belief.h"

namespace driftlab {

struct GaussianTypeSettings {
  OdometryCorrection correction;
  OdometryErrorModel error_model;  // the estimator's own belief
  std::optional<SystematicErrorPrior> systematic_prior;  // the augmented state, when given
};

const EstimatorType& gaussian_estimator_type();

}  // namespace driftlab
