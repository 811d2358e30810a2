// SPDX-License-Identifier: Apache-2.0
// `type: mcl` (§5): Markov localization with samples, weighed by the sonar
// model or the laser's, from a known start or globally over the map's free space.
#pragma once

#include "estimators/mcl_settings.h"
#include "estimators/sampled_pose_settings.h"
#include "sim/estimator_types/estimator_type.h"
#include "sim/estimator_types/odometry_belief.h"

namespace driftlab {

struct MclTypeSettings {
  OdometryCorrection correction;
  OdometryErrorModel error_model;
  SampledPoseSettings samples;
  MclSettings mcl;
};

const EstimatorType& mcl_estimator_type();

}  // namespace driftlab
