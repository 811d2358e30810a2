// SPDX-License-Identifier: Apache-2.0
// The built-in Gaussian pose (§4, Eq 4.19) as a plugin: what `driftlab bench`
// runs side by side with the built-in type to measure what the plugin
// boundary costs, and the smallest complete plugin to start from.
//   estimators:
//     gaussian_plugin:
//       type: plugin
//       library: <prefix>/lib/driftlab/plugins/libdriftlab_gaussian_plugin.so
//       estimator: gaussian
//       params:
//         error_model: {k_range_m2_per_m: 1e-6, k_turn_rad2_per_rad: 5e-6, k_drift_rad2_per_m: 3e-5}
//         correction: {distance_scale: 1.0, turn_scale: 1.0, drift_rad_per_m: 0.0}
#include <limits>
#include <memory>

#include "estimators/estimator_plugin.h"
#include "estimators/gaussian_pose.h"

namespace {

using driftlab::ParamReader;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::unique_ptr<driftlab::PoseEstimator> make_gaussian(const driftlab::EstimatorContext& context, ParamReader& params) {
  ParamReader& model = params.map("error_model");
  driftlab::OdometryErrorModel error_model;
  error_model.k_range_m2_per_m = model.required_number("k_range_m2_per_m", 0.0, kInfinity);
  error_model.k_turn_rad2_per_rad = model.required_number("k_turn_rad2_per_rad", 0.0, kInfinity);
  error_model.k_drift_rad2_per_m = model.required_number("k_drift_rad2_per_m", 0.0, kInfinity);
  ParamReader& correction_params = params.map("correction");
  driftlab::OdometryCorrection correction;
  correction.distance_scale = correction_params.number("distance_scale", correction.distance_scale, 1e-6, kInfinity);
  correction.turn_scale = correction_params.number("turn_scale", correction.turn_scale, 1e-6, kInfinity);
  correction.drift_rad_per_m = correction_params.number("drift_rad_per_m", correction.drift_rad_per_m, -kInfinity, kInfinity);
  return std::make_unique<driftlab::GaussianPoseEstimator>(
      context.name, context.geometry, error_model, correction,
      driftlab::GaussianPose{context.X_map_base_start, context.start_covariance});
}

void register_types(driftlab::EstimatorRegistry& registry) { registry.add("gaussian", make_gaussian); }

}  // namespace

DRIFTLAB_ESTIMATOR_PLUGIN(register_types)
