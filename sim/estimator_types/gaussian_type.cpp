// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/gaussian_type.h"

#include "estimators/gaussian_pose.h"

namespace driftlab {

namespace {

SystematicErrorPrior read_systematic_prior(YamlMap& map) {
  const NumberRule up_to_one{0.0, 1.0, false};
  SystematicErrorPrior p;
  p.distance_scale_sigma = map.number("distance_scale_sigma", 0.0, up_to_one);
  p.turn_scale_sigma = map.number("turn_scale_sigma", 0.0, up_to_one);
  p.drift_sigma_rad_per_m = map.number("drift_sigma_rad_per_m", 0.0, up_to_one);
  p.distance_scale_walk_per_m = map.number("distance_scale_walk_per_m", 0.0, up_to_one);
  p.turn_scale_walk_per_rad = map.number("turn_scale_walk_per_rad", 0.0, up_to_one);
  p.drift_walk_rad2_per_m3 = map.number("drift_walk_rad2_per_m3", 0.0, up_to_one);
  return p;
}

GaussianTypeSettings read_gaussian(YamlMap& entry, const EstimatorReading&) {
  const OdometryBelief belief = read_odometry_belief(entry);
  GaussianTypeSettings settings{belief.correction, belief.error_model, std::nullopt};
  if (entry.has("systematic_prior")) {
    YamlMap prior = entry.map("systematic_prior");
    settings.systematic_prior = read_systematic_prior(prior);
    prior.finish();
  }
  return settings;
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
