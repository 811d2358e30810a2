// Builds the estimators a setup asks for, each from the setup's start pose
// with the robot's calibrated odometry geometry; the sampled ones draw from
// their own stream, named after the estimator and seeded by the setup's seed.
#pragma once

#include <memory>
#include <vector>

#include "estimators/pose_estimator.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup);

}  // namespace driftlab
