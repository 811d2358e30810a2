// SPDX-License-Identifier: Apache-2.0
// Builds the estimators a setup asks for, each from the setup's start pose
// with the robot's calibrated odometry geometry; the sampled ones draw from
// their own stream, named after the estimator and seeded by the setup's seed.
// A plugin's or a program's estimator is built from its EstimatorContext and
// its `params:`, behind a CheckedEstimator.
#pragma once

#include <memory>
#include <vector>

#include "estimators/estimator_plugin.h"
#include "estimators/pose_estimator.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup);

// What the setup gives an estimator named `name`: the robot, the map (null
// without a world), the start pose and the seed.
EstimatorContext estimator_context(const EstimationSetup& setup, const std::string& name,
                                   std::shared_ptr<const Map2D> map);

// Builds each plugin estimator once and drops it, so that a bad or unknown
// parameter is refused (ConfigError at its key) when the config is read, not
// when a run starts.
void check_plugin_params(const EstimationSetup& setup);

}  // namespace driftlab
