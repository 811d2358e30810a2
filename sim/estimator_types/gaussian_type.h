// SPDX-License-Identifier: Apache-2.0
// `type: gaussian` (§4): the pose as a mean and a covariance, propagated by
// the error model's Jacobians and started from the setup's start covariance.
#pragma once

#include "sim/estimator_types/estimator_type.h"
#include "sim/estimator_types/odometry_belief.h"

namespace driftlab {

struct GaussianTypeSettings {
  OdometryCorrection correction;
  OdometryErrorModel error_model;  // the estimator's own belief
};

const EstimatorType& gaussian_estimator_type();

}  // namespace driftlab
