// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/gaussian_type.h"

#include "estimators/gaussian_pose.h"

namespace driftlab {

namespace {

GaussianTypeSettings read_gaussian(YamlMap& entry, const EstimatorReading&) {
  const OdometryBelief belief = read_odometry_belief(entry);
  return {belief.correction, belief.error_model, read_systematic_prior_block(entry)};
}

std::unique_ptr<PoseEstimator> make_gaussian(const EstimatorContext& context, const GaussianTypeSettings& settings) {
  if (settings.systematic_prior) {
    return std::make_unique<AugmentedGaussianPoseEstimator>(context.name, context.geometry, settings.error_model,
                                                            settings.correction, *settings.systematic_prior,
                                                            GaussianPose{context.X_map_base_start, context.start_covariance});
  }
  return std::make_unique<GaussianPoseEstimator>(context.name, context.geometry, settings.error_model,
                                                 settings.correction,
                                                 GaussianPose{context.X_map_base_start, context.start_covariance});
}

}  // namespace

const EstimatorType& gaussian_estimator_type() {
  static const EstimatorType type = typed_estimator_type("gaussian", read_gaussian, make_gaussian);
  return type;
}

}  // namespace driftlab
