// SPDX-License-Identifier: Apache-2.0
// Builds the estimators a setup asks for, each by its type's factory
// (sim/estimator_types/) from the EstimatorContext the setup gives it: the
// robot's calibrated odometry geometry, its sensors, the map, the start and
// the seed. Built-in types and a plugin's are made the same way.
#pragma once

#include <memory>
#include <vector>

#include "estimators/estimator_context.h"
#include "estimators/pose_estimator.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup);

// What the setup gives an estimator named `name`: the robot, the map (null
// without a world), the start pose and its covariance, and the seed.
EstimatorContext estimator_context(const EstimationSetup& setup, const std::string& name,
                                   std::shared_ptr<const Map2D> map);

}  // namespace driftlab
