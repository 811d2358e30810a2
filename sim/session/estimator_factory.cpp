#include "sim/session/estimator_factory.h"

#include <cmath>

#include "estimators/dead_reckoning.h"
#include "estimators/gaussian_pose.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/random_stream.h"
#include "estimators/sampled_pose.h"
#include "sim/model/world_map.h"

namespace driftlab {

std::vector<std::unique_ptr<PoseEstimator>> make_estimators(const EstimationSetup& setup) {
  std::vector<std::unique_ptr<PoseEstimator>> estimators;
  const DiffDriveGeometry nominal = setup.odometry_geometry();
  std::shared_ptr<const Map2D> map;  // built once, for the estimators that read the map
  std::vector<Pose2> sonars_base;
  for (const SonarMount& mount : setup.robot.sonars) {
    const Eigen::Isometry3d& X = mount.X_base_sonar;
    sonars_base.push_back({X.translation().x(), X.translation().y(), std::atan2(X.linear()(1, 0), X.linear()(0, 0))});
  }
  for (const EstimatorConfig& config : setup.estimators) {
    switch (config.type) {
      case EstimatorConfig::Type::kDeadReckoning:
        estimators.push_back(std::make_unique<DeadReckoning>(config.name, nominal, setup.X_map_base_start,
                                                             config.integration, config.correction));
        break;
      case EstimatorConfig::Type::kGaussian:
        estimators.push_back(std::make_unique<GaussianPoseEstimator>(
            config.name, nominal, config.error_model, config.correction, GaussianPose{setup.X_map_base_start, Eigen::Matrix3d::Zero()}));
        break;
      case EstimatorConfig::Type::kSamples:
        estimators.push_back(std::make_unique<SampledPoseEstimator>(
            config.name, nominal, config.error_model, config.correction, setup.X_map_base_start, config.samples,
            RandomStream(setup.seed, "estimator/" + config.name)));
        break;
      case EstimatorConfig::Type::kMcl:
        if (!map) map = std::make_shared<const Map2D>(build_map(setup.world));
        estimators.push_back(std::make_unique<MonteCarloLocalization>(
            config.name, nominal, config.error_model, config.correction, setup.X_map_base_start, config.samples,
            RandomStream(setup.seed, "estimator/" + config.name), map, sonars_base, config.mcl));
        break;
    }
  }
  return estimators;
}

}  // namespace driftlab
