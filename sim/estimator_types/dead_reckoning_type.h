// SPDX-License-Identifier: Apache-2.0
// `type: dead_reckoning` (§1.3): the odometry integrated, straight then turn
// or along the arc, with the entry's systematic correction.
#pragma once

#include "estimators/dead_reckoning.h"
#include "sim/estimator_types/estimator_type.h"

namespace driftlab {

struct DeadReckoningTypeSettings {
  OdometryIntegration integration = OdometryIntegration::kStraightThenTurn;
  OdometryCorrection correction;
};

const EstimatorType& dead_reckoning_estimator_type();

}  // namespace driftlab
